#pragma once
// The nominal policy of the paper (Algorithm 1, "glide or keep speed", after GLOSA): from the
// time to the intersection T_I = d / v and the signal's time to green T_G and green end
// T_E = T_G + T_g,
//   T_G <= T_I <= T_E  → keep speed: it arrives in green as it drives;
//   T_G >  T_I         → glide so as to arrive when it turns green;
//   otherwise          → drive by IDM (it cannot make this green).
// Gliding is a constant deceleration that reaches the stop line exactly at T_G, a = 2(d − v·T_G)
// / T_G², arriving at v_f = 2d / T_G − v (the paper's "gliding (constant deceleration
// throughout)"; its v_target = d / T_G is the mean speed of that glide). Dropping to d / T_G at
// once and crawling there costs more CO2 than stopping: NeuralMOVES rates a car crawling at
// 1–6 m/s near 1.6 g/s and an idling one at 0.79 g/s. For the same reason a glide that would
// arrive slower than `min_arrival_speed_m_s` is not worth it: the vehicle stops at the red as
// IDM does. "Keep speed" drives on as IDM would (this library's IDM, behind the leader), since it
// arrives in green anyway. Every commanded acceleration is bounded by the configured limits and
// never above what IDM allows behind the leader, so the nominal never closes in on a vehicle
// faster than a human would. In IDM mode a signal that is not green now acts as a stopped
// vehicle at the stop line; lane changes (a vehicle whose lane does not continue its route) also
// stay with the driver model.
#include "control/idm.hpp"
#include "control/perception.hpp"
#include "control/safe_following.hpp"

namespace eco::control {

struct NominalParams {
  // The AVs' car following while they keep speed or glide: the humans' IDM with a 0.6 s time
  // headway, a cooperative-ACC gap; the safety layer still bounds it at a 1 s reaction.
  IdmParams idm = [] {
    IdmParams p;
    p.time_headway_s = 0.6;
    return p;
  }();
  double max_accel_m_s2 = 2.6;
  double max_decel_m_s2 = 4.5;
  double step_s = 0.5;
  // Below this speed T_I is meaningless (a queued vehicle): drive by IDM.
  double min_speed_m_s = 0.5;
  // A glide arriving slower than this is not worth it (see above): stop by IDM instead.
  double min_arrival_speed_m_s = 6.0;
  // Which green T_G and T_E describe. false: the signal's next green (the current one while it
  // lasts), so a vehicle that cannot make it drives by IDM and stops at the red. true: the first
  // green it can still reach at its current speed, found from the signal's cycle (a later one when
  // T_I > T_E), so such a vehicle glides toward the green after the red instead.
  bool reachable_green = false;
  // Who drives an AV in IDM mode. false: SUMO's driver model (the humans' IDM), which also opens
  // gaps for vehicles that must change lanes into its lane. true: this library's IDM (`idm`
  // above) commands it as the paper's Algorithm 1 does (v_target = v_IDM), so that MRTL's
  // residual also acts on the approach to a red it cannot glide to, but only while it moves at
  // min_speed_m_s or faster with no vehicle ahead on a neighbouring lane within merge_watch_m:
  // a queued AV, or one that a neighbour may have to merge in front of, stays with the driver
  // model, which makes room (docs/findings.md: commanding it there cost up to a fifth of the
  // throughput on multi-lane approaches).
  bool commands_moving_idm = false;
  double merge_watch_m = 50.0;
  // The safety layer every AV command passes through (`safety.safe_following` of the config).
  SafeFollowing safe_following;
};

enum class NominalMode { keep_speed, glide, idm };

struct NominalAction {
  NominalMode mode = NominalMode::idm;
  double target_speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
};

NominalAction nominal_action(const Perception& p, const NominalParams& params);

// Whether the nominal controller commands this action or leaves the AV to its driver model for
// the step: it commands where it keeps speed or glides, and in IDM mode only with
// commands_moving_idm, toward a signal, while the AV moves, needs no lane change and has no
// vehicle ahead on a neighbouring lane within merge_watch_m.
bool nominal_commands(const NominalAction& action, const Perception& p,
                      const NominalParams& params);

// Acceleration bounds every controller's output passes through: finite, inside the limits, and
// no speed below zero at the next step.
double limit_acceleration(double accel_m_s2, double speed_m_s, const NominalParams& params);

}  // namespace eco::control
