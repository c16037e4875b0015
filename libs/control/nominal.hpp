#pragma once
// The nominal policy of the paper (Algorithm 1, "glide or keep speed", after GLOSA): from the
// time to the intersection T_I = d / v and the signal's time to green T_G and green end
// T_E = T_G + T_g,
//   T_G <= T_I <= T_E  → keep the current speed (it arrives in green);
//   T_G >= T_I         → glide at d / T_G so as to arrive when it turns green;
//   otherwise          → drive by IDM (it cannot make this green).
// "Keep speed" is read as "keep arriving in green": the vehicle is not slowed, and may speed up
// as IDM would as long as it does not reach the stop line before the green starts (speed at most
// d / T_G); taken literally, a vehicle leaving a queue at walking pace would hold that pace
// through the whole green. Glide and keep both end in one acceleration: toward the speed cap
// within one step, bounded by the configured limits and never above what IDM allows behind the
// leader, so the nominal never closes in on a vehicle faster than a human would. In IDM mode a
// signal that is not green now acts as a stopped vehicle at the stop line; a deployed policy
// hands an IDM-mode vehicle to its own driver model (the paper's v_target = v_IDM), which also
// keeps lane changes (a vehicle whose lane does not continue its route) with that model.
#include "control/idm.hpp"
#include "control/perception.hpp"

namespace eco::control {

struct NominalParams {
  IdmParams idm;
  double max_accel_m_s2 = 2.6;
  double max_decel_m_s2 = 4.5;
  double step_s = 0.5;
  // Below this speed T_I is meaningless (a queued vehicle): drive by IDM.
  double min_speed_m_s = 0.5;
};

enum class NominalMode { keep_speed, glide, idm };

struct NominalAction {
  NominalMode mode = NominalMode::idm;
  double target_speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
};

NominalAction nominal_action(const Perception& p, const NominalParams& params);

// Acceleration bounds every controller's output passes through: finite, inside the limits, and
// no speed below zero at the next step.
double limit_acceleration(double accel_m_s2, double speed_m_s, const NominalParams& params);

}  // namespace eco::control
