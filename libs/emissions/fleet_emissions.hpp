#pragma once
// Emissions of a whole simulated fleet per step: the vehicles of each NeuralMOVES class are
// evaluated together in one batch, with the classes and weather of a fleet configuration.
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include "emissions/batch_evaluator.hpp"
#include "emissions/fleet_config.hpp"
#include "emissions/neural_moves.hpp"

namespace eco::emissions {

class FleetEmissions {
 public:
  // Reads the fleet file and loads only the submodels it uses.
  static FleetEmissions from_config(const std::filesystem::path& fleet_file);
  FleetEmissions(FleetConfig config, NeuralMoves model);

  // The batch group of a SUMO vehicle type: one per distinct vehicle class. Throws
  // std::out_of_range for a type the fleet file neither lists nor covers by a default.
  std::size_t group_of(std::string_view vehicle_type) const;

  // Per-step scratch: add the vehicles of a step, evaluate once, read the rates back.
  class Batch {
   public:
    struct Result {
      std::size_t vehicle;  // the caller's index passed to add()
      double co2_g_per_s;
    };
    void clear();
    void add(std::size_t group, std::size_t vehicle, double speed_m_s, double accel_m_s2,
             double grade_pct);
    void evaluate();
    const std::vector<Result>& results() const { return results_; }

   private:
    friend class FleetEmissions;
    struct Group {
      BatchEvaluator evaluator;
      std::vector<float> speed, accel, grade, rate;
      std::vector<std::size_t> vehicles;
    };
    std::vector<Group> groups_;
    std::vector<Result> results_;
  };
  // Batches borrow the model: they must not outlive this object.
  Batch make_batch() const;

  const FleetConfig& config() const { return config_; }

 private:
  FleetConfig config_;
  std::unique_ptr<NeuralMoves> model_;  // stable address for the evaluators' submodel pointers
  std::vector<VehicleClass> classes_;
};

}  // namespace eco::emissions
