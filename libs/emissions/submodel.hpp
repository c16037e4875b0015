#pragma once
// One NeuralMOVES submodel (one vehicle cohort) and its exact, double-precision evaluation, used
// by the command-line tool and as the reference the fast batch path is tested against.
#include "emissions/network.hpp"
#include "emissions/operating_point.hpp"
#include "emissions/vehicle_class.hpp"

namespace eco::emissions {

class Submodel {
 public:
  Submodel(VehicleClass vehicle_class, double idling_g_per_s, const Network<double>& network);

  const VehicleClass& vehicle_class() const { return vehicle_class_; }
  // The floor of the rate: what the engine emits idling, from MOVES' idling table.
  double idling_g_per_s() const { return idling_g_per_s_; }

  // CO2 rate in g/s: inputs clamped to the training envelope (see operating_point.hpp), then the
  // network output floored at idling_g_per_s(). Inputs must be finite.
  double rate_g_per_s(const Ambient& ambient, double speed_m_per_s, double accel_m_per_s2,
                      double grade_pct) const;

  // The bare network output: no clamping, no floor. For comparison with reference evaluations;
  // it can be below idling and even negative.
  double raw_output_g_per_s(const Ambient& ambient, double speed_m_per_s, double accel_m_per_s2,
                            double grade_pct) const;

  const Network<double>& exact_network() const { return exact_; }
  // The same weights rounded to float once at load, for the batch path.
  const Network<float>& fast_network() const { return fast_; }

 private:
  VehicleClass vehicle_class_;
  double idling_g_per_s_;
  Network<double> exact_;
  Network<float> fast_;
};

}  // namespace eco::emissions
