#include "emissions/cycle_emissions.hpp"

#include <stdexcept>

namespace eco::emissions {

CycleEmissions cycle_emissions(const DrivingCycle& cycle, const Submodel& submodel,
                               const Ambient& ambient) {
  const auto& samples = cycle.samples;
  if (samples.size() < 2) {
    throw std::invalid_argument("cycle_emissions: a driving cycle needs at least two samples");
  }
  CycleEmissions out;
  out.steps.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const CycleSample& s = samples[i];
    StepEmission step;
    step.dt_s = i + 1 < samples.size() ? samples[i + 1].t_s - s.t_s : s.t_s - samples[i - 1].t_s;
    step.co2_g_per_s =
        submodel.rate_g_per_s(ambient, s.speed_m_per_s, s.accel_m_per_s2, s.grade_pct);
    step.co2_g = step.co2_g_per_s * step.dt_s;
    out.total_co2_g += step.co2_g;
    out.steps.push_back(step);
  }
  return out;
}

}  // namespace eco::emissions
