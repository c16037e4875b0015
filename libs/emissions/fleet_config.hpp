#pragma once
// Which emission model each SUMO vehicle type uses, and the weather of the runs: the link from
// a scenario's vType ids ("human", "av") to NeuralMOVES vehicle classes. See
// configs/emissions/fleet.yaml for the format.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "emissions/operating_point.hpp"
#include "emissions/vehicle_class.hpp"

namespace eco::emissions {

struct FleetConfig {
  Ambient ambient;
  // Class of vehicle types not listed; without one, an unlisted type is an error.
  std::optional<VehicleClass> default_class;
  std::map<std::string, VehicleClass, std::less<>> vehicle_types;
  // The model folder, already resolved against the config file's folder; absent means
  // default_model_dir().
  std::optional<std::filesystem::path> model_dir;

  // The class for a SUMO vehicle type id; throws std::out_of_range for an unlisted type when
  // there is no default.
  const VehicleClass& class_for(std::string_view vehicle_type_id) const;
  // Every class the fleet can use, each once: what to load from the model file.
  std::vector<VehicleClass> classes() const;
  // model_dir when given, else default_model_dir().
  std::filesystem::path resolved_model_dir() const;
};

// Reads a fleet file. Errors are eco::config::ConfigError naming file, line and key. A relative
// model_dir is taken relative to the file's folder, so configs can sit next to their data.
FleetConfig load_fleet_config(const std::filesystem::path& file);

// The same from YAML text; `name` stands in for the file name in errors and `base_dir` for the
// folder relative model_dir values are resolved against.
FleetConfig parse_fleet_config(const std::string& text, const std::string& name,
                               const std::filesystem::path& base_dir = {});

}  // namespace eco::emissions
