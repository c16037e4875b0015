#pragma once
// CO2 rates of a tick's vehicles: NeuralMOVES through the same eco::emissions library the
// offline evaluation uses, one batch per class per tick. Behind an interface so the trip and
// totals logic can be tested with rates worked out by hand.
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "emissions/fleet_emissions.hpp"
#include "fleet_monitor/rejection_log.hpp"
#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

class RateModel {
 public:
  virtual ~RateModel() = default;
  // NeuralMOVES CO2 in g/s of each state, in order, into `out` (resized).
  virtual void rates(std::span<const VehicleSample> states, std::vector<double>& out,
                     WallTime now) = 0;
};

class NeuralMovesRates : public RateModel {
 public:
  // Both must outlive this object.
  NeuralMovesRates(const emissions::FleetEmissions& fleet, RejectionLog& log);
  void rates(std::span<const VehicleSample> states, std::vector<double>& out,
             WallTime now) override;

 private:
  std::size_t group_for(const std::string& vehicle_type, WallTime now);

  const emissions::FleetEmissions& fleet_;
  RejectionLog& log_;
  emissions::FleetEmissions::Batch batch_;
  std::unordered_map<std::string, std::size_t> groups_;  // vType → batch group, cached
  std::size_t fallback_group_ = 0;
  std::string fallback_name_;
};

}  // namespace eco::fleet_monitor
