#pragma once
// The NeuralMOVES model set: the submodels of neuralmoves.json, one per vehicle class, loaded
// with every field checked so that a damaged or mismatched file fails loudly at start-up
// instead of producing plausible but wrong emissions.
#include <cstddef>
#include <filesystem>
#include <map>
#include <span>
#include <vector>

#include "emissions/emission_error.hpp"
#include "emissions/submodel.hpp"
#include "emissions/vehicle_class.hpp"

namespace eco::emissions {

class NeuralMoves {
 public:
  // Loads and validates every submodel of `file` (a neuralmoves.json).
  static NeuralMoves load(const std::filesystem::path& file);

  // Loads only the submodels of `classes`, for a fast start: the other submodels are located
  // without converting their weights, so only their identity (model year, source type, fuel) is
  // read and checked for duplicates. Throws when a wanted class is not in the file.
  static NeuralMoves load(const std::filesystem::path& file, std::span<const VehicleClass> classes);

  // The submodel of a loaded class; throws EmissionModelError naming the file and the class.
  const Submodel& submodel(const VehicleClass& vehicle_class) const;
  // nullptr when the class was not loaded.
  const Submodel* find(const VehicleClass& vehicle_class) const;

  std::vector<VehicleClass> vehicle_classes() const;
  std::size_t size() const { return submodels_.size(); }
  const std::filesystem::path& file() const { return file_; }

 private:
  NeuralMoves(std::filesystem::path file, std::map<VehicleClass, Submodel> submodels);

  std::filesystem::path file_;
  std::map<VehicleClass, Submodel> submodels_;
};

}  // namespace eco::emissions
