#include "emissions/fleet_emissions.hpp"

#include <algorithm>
#include <stdexcept>

#include "emissions/model_location.hpp"

namespace eco::emissions {

FleetEmissions FleetEmissions::from_config(const std::filesystem::path& fleet_file) {
  FleetConfig config = load_fleet_config(fleet_file);
  const auto classes = config.classes();
  NeuralMoves model = NeuralMoves::load(model_file(config.resolved_model_dir()), classes);
  return FleetEmissions(std::move(config), std::move(model));
}

FleetEmissions::FleetEmissions(FleetConfig config, NeuralMoves model)
    : config_(std::move(config)),
      model_(std::make_unique<NeuralMoves>(std::move(model))),
      classes_(config_.classes()) {
  for (const auto& c : classes_) model_->submodel(c);  // fail now, not mid-episode
}

std::size_t FleetEmissions::group_of(std::string_view vehicle_type) const {
  const VehicleClass& c = config_.class_for(vehicle_type);
  return static_cast<std::size_t>(std::find(classes_.begin(), classes_.end(), c) -
                                  classes_.begin());
}

FleetEmissions::Batch FleetEmissions::make_batch() const {
  Batch batch;
  for (const auto& c : classes_) {
    batch.groups_.push_back(
        {BatchEvaluator(model_->submodel(c), config_.ambient), {}, {}, {}, {}, {}});
  }
  return batch;
}

void FleetEmissions::Batch::clear() {
  for (auto& g : groups_) {
    g.speed.clear();
    g.accel.clear();
    g.grade.clear();
    g.vehicles.clear();
  }
  results_.clear();
}

void FleetEmissions::Batch::add(std::size_t group, std::size_t vehicle, double speed_m_s,
                                double accel_m_s2, double grade_pct) {
  Group& g = groups_.at(group);
  g.speed.push_back(static_cast<float>(speed_m_s));
  g.accel.push_back(static_cast<float>(accel_m_s2));
  g.grade.push_back(static_cast<float>(grade_pct));
  g.vehicles.push_back(vehicle);
}

void FleetEmissions::Batch::evaluate() {
  results_.clear();
  for (auto& g : groups_) {
    if (g.vehicles.empty()) continue;
    g.rate.resize(g.vehicles.size());
    g.evaluator.rates_g_per_s(g.speed, g.accel, g.grade, g.rate);
    for (std::size_t i = 0; i < g.vehicles.size(); ++i) {
      results_.push_back({g.vehicles[i], g.rate[i]});
    }
  }
}

}  // namespace eco::emissions
