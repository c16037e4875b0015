#pragma once
// The Intelligent Driver Model (Treiber et al. 2000), the human-driving baseline and the
// nominal controller's fallback: a = a_max [1 - (v/v0)^delta - (s*/s)^2],
// s* = s0 + max(0, v T + v dv / (2 sqrt(a_max b))).
#include <optional>

namespace eco::control {

struct IdmParams {
  double max_accel_m_s2 = 2.6;      // a_max (SUMO's accel)
  double comfort_decel_m_s2 = 4.5;  // b (SUMO's decel)
  double time_headway_s = 1.0;      // T (SUMO's tau)
  double min_gap_m = 2.5;           // s0
  double delta = 4.0;
  // Sub-steps per simulation step: the IDM's ODE integrated explicitly over a 0.5 s step lags
  // enough to make platoons oscillate; SUMO integrates its IDM in 0.25 s sub-steps (idmStepping)
  // and so does this one by default, so a controlled vehicle in IDM mode drives like a human.
  int substeps = 2;
};

// What the ego vehicle follows: a vehicle, or a virtual stopped one at a red stop line.
struct Obstacle {
  double gap_m = 0.0;  // bumper to bumper
  double speed_m_s = 0.0;
};

// The IDM acceleration at this instant, toward desired speed v0, following `ahead` if present.
double idm_acceleration(const IdmParams& p, double speed_m_s, double desired_speed_m_s,
                        const std::optional<Obstacle>& ahead);

// The mean acceleration over a step of `step_s`, integrating the IDM in p.substeps sub-steps
// with the obstacle holding its speed.
double idm_step_acceleration(const IdmParams& p, double speed_m_s, double desired_speed_m_s,
                             const std::optional<Obstacle>& ahead, double step_s);

}  // namespace eco::control
