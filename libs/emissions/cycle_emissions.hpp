#pragma once
// CO2 of a whole driving cycle with the exact evaluation path: the per-step rates and masses the
// eco-emissions tool prints.
#include <vector>

#include "emissions/driving_cycle.hpp"
#include "emissions/operating_point.hpp"
#include "emissions/submodel.hpp"

namespace eco::emissions {

struct StepEmission {
  double dt_s = 0.0;         // time to the next sample; the last sample repeats the previous
  double co2_g_per_s = 0.0;  // Submodel::rate_g_per_s (clamped, floored)
  double co2_g = 0.0;        // co2_g_per_s * dt_s
};

struct CycleEmissions {
  std::vector<StepEmission> steps;  // one per sample
  double total_co2_g = 0.0;
};

// Throws std::invalid_argument for fewer than two samples, which leave the step length undefined.
CycleEmissions cycle_emissions(const DrivingCycle& cycle, const Submodel& submodel,
                               const Ambient& ambient);

}  // namespace eco::emissions
