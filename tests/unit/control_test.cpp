#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "config/yaml_section.hpp"
#include "control/idm.hpp"
#include "control/nominal.hpp"
#include "control/nominal_config.hpp"
#include "control/policy.hpp"
#include "control/safe_following.hpp"
#include "spat/signal_plan.hpp"
#include "spat/spat_frame.hpp"

namespace eco {
namespace {

using spat::LinkColour;
using spat::MovementTiming;
using spat::SignalPlan;

// SUMO's state letters read directly: G/g green, y/Y/u yellow, anything else not green.
LinkColour colour_of(char s) {
  if (s == 'G' || s == 'g') return LinkColour::green;
  if (s == 'y' || s == 'Y' || s == 'u') return LinkColour::yellow;
  return LinkColour::red;
}

// An independent reading of a fixed-time plan, walking its phases directly: the oracle that
// SPaT encoding followed by decoding must agree with.
MovementTiming movement_timing(const SignalPlan& plan, std::size_t phase, double remaining_s,
                               std::size_t link) {
  if (phase >= plan.phases.size()) throw std::out_of_range("signal plan has no such phase");
  for (const auto& p : plan.phases) {
    if (link >= p.state.size()) throw std::out_of_range("signal plan has no such link");
  }
  const std::size_t n = plan.phases.size();
  const auto colour_at = [&](std::size_t k) { return colour_of(plan.phases[k % n].state[link]); };

  MovementTiming t;
  t.colour = colour_at(phase);
  constexpr double inf = std::numeric_limits<double>::infinity();
  // Walk forward through at most two cycles: the rest of this colour, then the next green.
  double elapsed = remaining_s;
  std::size_t k = phase;
  while (k < phase + 2 * n && colour_at(k + 1) == t.colour)
    elapsed += plan.phases[++k % n].duration_s;
  t.time_to_change_s = k < phase + 2 * n ? elapsed : inf;
  if (t.colour == LinkColour::green) {
    t.time_to_green_s = 0.0;
    t.green_duration_s = t.time_to_change_s;
    return t;
  }
  while (k < phase + 2 * n && colour_at(k + 1) != LinkColour::green) {
    elapsed += plan.phases[++k % n].duration_s;
  }
  if (k >= phase + 2 * n) {
    t.time_to_green_s = t.green_duration_s = inf;
    return t;
  }
  t.time_to_green_s = elapsed;
  double green = 0.0;
  std::size_t g = k + 1;
  for (; g < k + 1 + n && colour_at(g) == LinkColour::green; ++g)
    green += plan.phases[g % n].duration_s;
  t.green_duration_s = green;
  return t;
}

MovementTiming via_spat(const SignalPlan& plan, std::size_t phase, double remaining,
                        std::size_t link) {
  const double now = 100.0;
  spat::ControllerState c{"C", plan, phase, now + remaining};
  return spat::decode_timing(spat::encode_spat(c, 7, now), static_cast<int>(link), now);
}

// The generated protected-left program: 9 phases; links 0-1 (through) 27 s green, 3 s yellow,
// 28 s red; link 2 (the protected left) its own 7 s green before them.
SignalPlan protected_left_plan() {
  return {{{7, "rrG"},
           {3, "rry"},
           {2, "rrr"},
           {27, "GGr"},
           {3, "yyr"},
           {2, "rrr"},
           {9, "rrr"},
           {3, "rrr"},
           {2, "rrr"}}};
}

// Link 0: 27 s green, 3 s yellow, 30 s red.
spat::SignalPlan plan() { return {{{27, "G"}, {3, "y"}, {2, "r"}, {26, "r"}, {2, "r"}}}; }

TEST(SignalPlan, TimingDuringGreen) {
  const auto t = via_spat(plan(), 0, 10.0, 0);
  EXPECT_EQ(t.colour, spat::LinkColour::green);
  EXPECT_EQ(t.time_to_green_s, 0.0);
  EXPECT_EQ(t.green_duration_s, 10.0);  // what is left of it
  EXPECT_EQ(t.time_to_change_s, 10.0);
}

TEST(SignalPlan, TimingDuringYellowAndRed) {
  const auto y = via_spat(plan(), 1, 1.0, 0);
  EXPECT_EQ(y.colour, spat::LinkColour::yellow);
  EXPECT_EQ(y.time_to_green_s, 1.0 + 30.0);
  EXPECT_EQ(y.green_duration_s, 27.0);
  const auto r = via_spat(plan(), 3, 5.0, 0);  // red phases merge
  EXPECT_EQ(r.colour, spat::LinkColour::red);
  EXPECT_EQ(r.time_to_green_s, 7.0);
  EXPECT_EQ(r.time_to_change_s, 7.0);
}

TEST(SignalPlan, NeverGreenAndBadIndices) {
  const spat::SignalPlan red{{{10, "r"}, {10, "r"}}};
  EXPECT_TRUE(std::isinf(via_spat(red, 0, 3, 0).time_to_green_s));
  EXPECT_THROW(via_spat(plan(), 9, 1, 0), std::out_of_range);
  EXPECT_THROW(via_spat(plan(), 0, 1, 4), std::out_of_range);
}

TEST(Spat, DecodedTimingMatchesThePlanForEveryPhaseAndLink) {
  // Links with different sequences.
  const SignalPlan p = protected_left_plan();
  for (std::size_t phase = 0; phase < p.phases.size(); ++phase) {
    for (double remaining : {0.5, p.phases[phase].duration_s}) {
      for (std::size_t link = 0; link < 3; ++link) {
        const auto a = movement_timing(p, phase, remaining, link);
        const auto b = via_spat(p, phase, remaining, link);
        EXPECT_EQ(a.colour, b.colour) << phase << " " << link;
        EXPECT_NEAR(a.time_to_green_s, b.time_to_green_s, 1e-9) << phase << " " << link;
        EXPECT_NEAR(a.green_duration_s, b.green_duration_s, 1e-9) << phase << " " << link;
        EXPECT_NEAR(a.time_to_change_s, b.time_to_change_s, 1e-9) << phase << " " << link;
      }
    }
  }
}

TEST(Spat, EventsFollowJ2735AndCoverACycle) {
  const spat::ControllerState c{"C", plan(), 0, 110.0};
  const auto frame = spat::encode_spat(c, 3, 100.0);
  ASSERT_EQ(frame.movements.size(), 1u);
  const auto& ev = frame.movements[0].events;
  ASSERT_GE(ev.size(), 3u);
  EXPECT_EQ(ev[0].phase, spat::MovementPhase::protected_movement_allowed);
  EXPECT_EQ(ev[0].likely_end_s, 110.0);
  EXPECT_EQ(ev[1].phase, spat::MovementPhase::permissive_clearance);
  EXPECT_EQ(ev[1].likely_end_s, 113.0);
  EXPECT_EQ(ev[2].phase, spat::MovementPhase::stop_and_remain);
  EXPECT_EQ(ev[2].likely_end_s, 143.0);  // the red phases merge into one event
  EXPECT_GE(ev.back().likely_end_s - 110.0, plan().cycle_s());
}

TEST(Idm, FreeRoadAndStandstill) {
  const control::IdmParams p;
  EXPECT_NEAR(control::idm_acceleration(p, 0.0, 10.0, std::nullopt), p.max_accel_m_s2, 1e-12);
  EXPECT_NEAR(control::idm_acceleration(p, 10.0, 10.0, std::nullopt), 0.0, 1e-12);
  // At standstill exactly s0 behind a stopped leader, IDM holds still.
  EXPECT_NEAR(control::idm_acceleration(p, 0.0, 10.0, control::Obstacle{p.min_gap_m, 0.0}), 0.0,
              1e-12);
  EXPECT_LT(control::idm_acceleration(p, 10.0, 15.0, control::Obstacle{5.0, 0.0}), -4.0);
}

control::Perception approaching(double v, double d, spat::MovementTiming signal) {
  control::Perception p;
  p.speed_m_s = v;
  p.speed_limit_m_s = 15.0;
  p.distance_to_stop_line_m = d;
  p.signal = signal;
  return p;
}

spat::MovementTiming red_for(double seconds, double green = 27.0) {
  return {spat::LinkColour::red, seconds, green, seconds};
}

TEST(Nominal, KeepsArrivingInGreen) {
  // 100 m at 10 m/s: T_I = 10 s; green now for 20 s: arrives in green, drives as IDM would.
  const auto a = control::nominal_action(approaching(10, 100, {spat::LinkColour::green, 0, 20, 20}),
                                         control::NominalParams{});
  EXPECT_EQ(a.mode, control::NominalMode::keep_speed);
  EXPECT_GE(a.accel_m_s2, 0.0);
}

TEST(Nominal, GlidesAtConstantDecelerationToArriveAtGreen) {
  // 160 m at 10 m/s: T_I = 16 s, green starts in 20 s. A constant deceleration of
  // 2 (160 - 10 * 20) / 20^2 = -0.2 m/s² covers the 160 m in exactly 20 s, arriving at 6 m/s.
  control::NominalParams params;
  params.min_arrival_speed_m_s = 5.0;
  const auto a = control::nominal_action(approaching(10, 160, red_for(20)), params);
  EXPECT_EQ(a.mode, control::NominalMode::glide);
  EXPECT_DOUBLE_EQ(a.accel_m_s2, -0.2);
  EXPECT_DOUBLE_EQ(a.target_speed_m_s, 10 - 0.2 * params.step_s);
  // Replaying the glide step by step lands on the stop line when the green starts.
  double v = 10, d = 160;
  for (double t = 0; t < 20 - 1e-9; t += params.step_s) {
    const auto step = control::nominal_action(approaching(v, d, red_for(20 - t)), params);
    ASSERT_EQ(step.mode, control::NominalMode::glide) << t;
    d -= (v + 0.5 * step.accel_m_s2 * params.step_s) * params.step_s;
    v += step.accel_m_s2 * params.step_s;
  }
  EXPECT_NEAR(d, 0.0, 1e-6);
  EXPECT_NEAR(v, 6.0, 1e-6);
}

TEST(Nominal, StopsByIdmRatherThanGlidingToACrawl) {
  // 100 m at 10 m/s, green in 20 s: the glide would arrive at 2·100/20 − 10 = 0 m/s, below the
  // 6 m/s worth gliding for: it stops at the red as IDM does.
  const control::NominalParams params;
  const auto a = control::nominal_action(approaching(10, 100, red_for(20)), params);
  EXPECT_EQ(a.mode, control::NominalMode::idm);
  control::NominalParams always = params;
  always.min_arrival_speed_m_s = 0.0;
  EXPECT_EQ(control::nominal_action(approaching(10, 100, red_for(20)), always).mode,
            control::NominalMode::glide);
  // Slower than d / T_G already, it arrives after the green starts: keep speed.
  const auto slow = control::nominal_action(approaching(4, 100, red_for(20)), params);
  EXPECT_EQ(slow.mode, control::NominalMode::keep_speed);
}

TEST(Nominal, DrivesIdmWhenTheGreenIsOutOfReach) {
  // 300 m at 5 m/s: T_I = 60 s, the green ends after 2 + 27 s.
  const auto a = control::nominal_action(approaching(5, 300, red_for(2)), control::NominalParams{});
  EXPECT_EQ(a.mode, control::NominalMode::idm);
  // Without SPaT, or queued, also IDM; the policy then leaves the vehicle to its driver model.
  control::Perception blind = approaching(10, 100, red_for(20));
  blind.signal.reset();
  EXPECT_EQ(control::nominal_action(blind, {}).mode, control::NominalMode::idm);
  control::NominalPolicy policy;
  EXPECT_FALSE(policy.acceleration(blind).has_value());
  EXPECT_TRUE(policy.acceleration(approaching(10, 160, red_for(20))).has_value());
}

TEST(Nominal, TargetsTheFirstReachableGreenWhenAsked) {
  // 200 m at 10 m/s: T_I = 20 s, but the green ends in 5 s. The cycle: 60 s, 27 s of green, so
  // the next green starts in 5 + 33 = 38 s. A glide of 2 (200 − 10·38) / 38² m/s² reaches the
  // line exactly then, at 2·200 / 38 − 10 ≈ 0.53 m/s: too slow to be worth it; from 300 m it
  // arrives at 2·300 / 38 − 10 ≈ 5.79 m/s, above a floor of 5 m/s.
  control::NominalParams params;
  params.min_arrival_speed_m_s = 5.0;
  control::Perception p = approaching(10, 300, {spat::LinkColour::green, 0, 5, 5});
  p.cycle = spat::CycleContext{60.0, 27.0, 30.0, 2};
  EXPECT_EQ(control::nominal_action(p, params).mode, control::NominalMode::idm);
  params.reachable_green = true;
  const auto a = control::nominal_action(p, params);
  EXPECT_EQ(a.mode, control::NominalMode::glide);
  EXPECT_DOUBLE_EQ(a.accel_m_s2, 2.0 * (300 - 10 * 38.0) / (38.0 * 38.0));
  p.distance_to_stop_line_m = 200;
  EXPECT_EQ(control::nominal_action(p, params).mode, control::NominalMode::idm);
  // Without the cycle there is no later green to look for.
  p.distance_to_stop_line_m = 300;
  p.cycle.reset();
  EXPECT_EQ(control::nominal_action(p, params).mode, control::NominalMode::idm);
  // Read from the config's `target_green`.
  const auto read = [](const std::string& value) {
    return control::read_nominal_params(
        config::load_text("target_green: " + value + "\n", "nominal.yaml"), 0.5);
  };
  EXPECT_TRUE(read("reachable").reachable_green);
  EXPECT_FALSE(read("next").reachable_green);
  EXPECT_THROW(read("later"), std::exception);
}

TEST(Nominal, CommandsItsIdmModeOnlyWhileMovingWhenAsked) {
  // 100 m at 10 m/s toward a red that turns green in 30 s: a glide would arrive at
  // 2·100 / 30 − 10 < 0, so the nominal stops by IDM.
  const control::Perception moving = approaching(10, 100, red_for(30));
  control::NominalParams params;
  ASSERT_EQ(control::nominal_action(moving, params).mode, control::NominalMode::idm);
  EXPECT_FALSE(control::NominalPolicy(params).acceleration(moving).has_value());
  params.commands_moving_idm = true;
  const auto command = control::NominalPolicy(params).acceleration(moving);
  ASSERT_TRUE(command.has_value());
  EXPECT_DOUBLE_EQ(*command, control::nominal_action(moving, params).accel_m_s2);
  // Queued, due a lane change, or with no signal ahead, the driver model keeps the AV.
  control::Perception queued = approaching(0.2, 10, red_for(30));
  control::Perception changing = moving;
  changing.needs_lane_change = true;
  control::Perception blind = moving;
  blind.signal.reset();
  // A vehicle ahead on a neighbouring lane within merge_watch_m may merge in front of it.
  control::Perception beside = moving;
  beside.left_leader = control::Neighbour{params.merge_watch_m - 1.0, 9.0};
  control::Perception further = moving;
  further.right_leader = control::Neighbour{params.merge_watch_m + 1.0, 9.0};
  EXPECT_TRUE(control::NominalPolicy(params).acceleration(further).has_value());
  for (const auto& p : {queued, changing, blind, beside}) {
    EXPECT_FALSE(control::NominalPolicy(params).acceleration(p).has_value());
  }
  // Read from the config's `idm_mode` and `merge_watch_m`, and recorded only when the mode is
  // not the default, so that policies trained before these keys still match.
  const auto read = [](const std::string& text) {
    return control::read_nominal_params(config::load_text(text, "nominal.yaml"), 0.5);
  };
  const auto commanded = read("idm_mode: commanded_while_moving\nmerge_watch_m: 30\n");
  EXPECT_TRUE(commanded.commands_moving_idm);
  EXPECT_DOUBLE_EQ(commanded.merge_watch_m, 30.0);
  EXPECT_FALSE(read("idm_mode: driver_model\n").commands_moving_idm);
  EXPECT_THROW(read("idm_mode: commanded\n"), std::exception);
  EXPECT_THROW(read("merge_watch_m: -1\n"), std::exception);
  EXPECT_EQ(control::describe_nominal(read("idm_mode: driver_model\n")),
            control::describe_nominal({}));
  EXPECT_EQ(control::nominal_differences(control::describe_nominal({}),
                                         control::describe_nominal(commanded)),
            "idm_mode: (none), here commanded_while_moving; merge_watch_m: (none), here 30");
  // What the observation depends on is the same under either mode.
  EXPECT_EQ(control::observed_nominal(control::describe_nominal(commanded)),
            control::describe_nominal({}));
}

TEST(Nominal, NeverClosesInFasterThanIdm) {
  control::Perception p = approaching(10, 160, red_for(20));  // gliding
  p.leader = control::Neighbour{6.0, 0.0};                    // stopped car 6 m ahead
  const control::NominalParams params;
  const auto a = control::nominal_action(p, params);
  EXPECT_DOUBLE_EQ(a.accel_m_s2, -params.max_decel_m_s2);
}

TEST(Nominal, LimitsRejectNonFiniteAndReversing) {
  const control::NominalParams params;
  EXPECT_EQ(control::limit_acceleration(NAN, 5, params), -params.max_decel_m_s2);
  EXPECT_EQ(control::limit_acceleration(99, 5, params), params.max_accel_m_s2);
  EXPECT_DOUBLE_EQ(control::limit_acceleration(-4, 1, params), -2.0);  // stops, never reverses
}

// Krauss' safe speed, checked against its definition: from v_safe, reacting for tau and then
// braking at b, the AV stops within gap + the leader's own braking distance at b.
TEST(SafeFollowing, SafeSpeedStopsBehindABrakingLeader) {
  const control::SafeFollowing safety;
  for (double gap : {3.0, 10.0, 40.0}) {
    for (double leader : {0.0, 5.0, 12.0}) {
      control::Perception p = approaching(10, 200, red_for(20));
      p.leader = control::Neighbour{gap, leader};
      const double v = control::safe_speed(p, safety, 0.5);
      const double b = safety.decel_m_s2;
      const double own = v * safety.reaction_s + v * v / (2 * b);
      const double room = gap - safety.min_gap_m + leader * leader / (2 * b);
      EXPECT_NEAR(own, std::max(room, 0.0), 1e-9) << gap << " " << leader;
    }
  }
  control::Perception free = approaching(10, 200, {spat::LinkColour::green, 0, 20, 20});
  EXPECT_TRUE(std::isinf(control::safe_speed(free, safety, 0.5)));
}

// A red stop line is a stopped obstacle with nothing to react to, until the green: the bound is the
// speed from which, after the next step at that speed, braking at b stops exactly on the line, or
// reaches it no earlier than the green.
TEST(SafeFollowing, StopsAtARedLineItWouldReachBeforeTheGreen) {
  const control::SafeFollowing safety;
  const double b = safety.decel_m_s2;
  const auto stops_within = [&](double v, double decel) { return v * 0.5 + v * v / (2 * decel); };
  EXPECT_NEAR(stops_within(control::safe_speed(approaching(10, 30, red_for(20)), safety, 0.5), b),
              30, 1e-9);
  // 30 m at 10 m/s takes 3 s: a green in 2 s is there first, the AV keeps its speed.
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(0.0, approaching(10, 30, red_for(2)), safety, 0.5), 0);
  // Half a step short of the line when the green comes: it only has to not pass it in this step.
  const double just =
      control::keep_safe_speed(0.0, approaching(9.91, 4.93, red_for(0.5)), safety, 0.5);
  EXPECT_NEAR((9.91 + just * 0.5) * 0.5, 4.93, 1e-9);
  EXPECT_GT(just, -0.2);
  // A green due now is green for the next move: nothing to stop for.
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(1.0, approaching(9, 0.5, red_for(0)), safety, 0.5), 1);
  // 15 m before the line at 10 m/s: down to the bound, braking less than comfortably.
  const control::Perception near = approaching(10, 15, red_for(20));
  const double gentle = control::keep_safe_speed(2.0, near, safety, 0.5);
  EXPECT_NEAR(10 + gentle * 0.5, control::safe_speed(near, safety, 0.5), 1e-9);
  EXPECT_GT(gentle, -b);
  // 5.5 m before it: braking harder than comfortable, as the emergency bound asks.
  const control::Perception late = approaching(10, 5.5, red_for(20));
  const double hard = control::keep_safe_speed(2.0, late, safety, 0.5);
  EXPECT_LT(hard, -b);
  EXPECT_NEAR(stops_within(10 + hard * 0.5, safety.max_decel_m_s2), 5.5, 1e-9);
  // Past the line (inside the junction) there is nothing left to stop for.
  EXPECT_TRUE(std::isinf(control::safe_speed(approaching(10, -1, red_for(20)), safety, 0.5)));
}

// SUMO reports a foe crossing the junction as a leader a few metres ahead of an AV that is still
// far from its stop line (the gap stands for the foe's time to clear the conflict point). A
// leader past the line binds no harder than a car standing on the line, on red and on green.
TEST(SafeFollowing, ALeaderPastTheStopLineBindsNoHarderThanACarOnTheLine) {
  const control::SafeFollowing safety;
  const spat::MovementTiming green{spat::LinkColour::green, 0, 20, 20};
  for (const auto& signal : {red_for(20), green}) {
    control::Perception p = approaching(9, 27, signal);
    p.leader = control::Neighbour{3.6, 2.6};
    p.leader_beyond_stop_line = true;
    control::Perception on_line = p;
    on_line.leader = control::Neighbour{27 + safety.min_gap_m, 0.0};
    on_line.leader_beyond_stop_line = false;
    EXPECT_DOUBLE_EQ(control::safe_speed(p, safety, 0.5),
                     control::safe_speed(on_line, safety, 0.5));
    EXPECT_DOUBLE_EQ(control::keep_safe_speed(0.0, p, safety, 0.5), 0.0);  // room to spare
    // The same leader in the AV's lane, before the line, brakes it harder than comfortable.
    control::Perception in_lane = p;
    in_lane.leader_beyond_stop_line = false;
    EXPECT_LT(control::keep_safe_speed(0.0, in_lane, safety, 0.5), -safety.decel_m_s2);
  }
  // Near the line the AV brakes to stop on it, comfortably while it still can.
  control::Perception near = approaching(9, 12, green);
  near.leader = control::Neighbour{0.0, 1.0};
  near.leader_beyond_stop_line = true;
  const double a = control::keep_safe_speed(0.0, near, safety, 0.5);
  EXPECT_LT(a, 0.0);
  EXPECT_GE(a, -safety.decel_m_s2);
  // A leader past the line that is further than the line binds as it is.
  control::Perception far = approaching(9, 12, green);
  far.leader = control::Neighbour{20.0, 0.0};
  far.leader_beyond_stop_line = true;
  control::Perception far_in_lane = far;
  far_in_lane.leader_beyond_stop_line = false;
  EXPECT_DOUBLE_EQ(control::safe_speed(far, safety, 0.5),
                   control::safe_speed(far_in_lane, safety, 0.5));
}

// A yellow is a stop line only while the AV can still keep to its bound braking at b; closer, it
// clears the junction during the yellow, as SUMO's drivers do.
TEST(SafeFollowing, StopsForAYellowOnlyWhileItComfortablyCan) {
  const control::SafeFollowing safety;
  const spat::MovementTiming yellow{spat::LinkColour::yellow, 5, 27, 3};
  const double v = control::safe_speed(approaching(10, 20, yellow), safety, 0.5);
  EXPECT_NEAR(v * 0.5 + v * v / (2 * safety.decel_m_s2), 20, 1e-9);
  EXPECT_TRUE(std::isinf(control::safe_speed(approaching(10, 8, yellow), safety, 0.5)));
}

TEST(SafeFollowing, LowersOnlyCommandsThatWouldBreakIt) {
  const control::SafeFollowing safety;
  control::Perception p = approaching(10, 200, red_for(20));
  p.leader = control::Neighbour{60.0, 10.0};  // far ahead, same speed: anything goes
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(2.0, p, safety, 0.5), 2.0);
  p.leader = control::Neighbour{20.0, 0.0};  // stopped 20 m ahead: v_safe ≈ 8.8 m/s
  EXPECT_NEAR(10 + control::keep_safe_speed(2.0, p, safety, 0.5) * 0.5,
              control::safe_speed(p, safety, 0.5), 1e-9);
  // Stopped 12 m ahead: v_safe ≈ 5.8 m/s, but braking comfortably still stops it in time.
  p.leader = control::Neighbour{12.0, 0.0};
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(2.0, p, safety, 0.5), -safety.decel_m_s2);
  p.leader = control::Neighbour{8.5, 0.0};  // cut in closer: harder, to keep the emergency bound
  const double a = control::keep_safe_speed(2.0, p, safety, 0.5);
  EXPECT_LT(a, -safety.decel_m_s2);
  EXPECT_NEAR(10 + a * 0.5, control::emergency_speed(p, safety, 0.5), 1e-9);
  p.leader = control::Neighbour{2.0, 0.0};  // touching: emergency braking, no more
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(0.0, p, safety, 0.5), -safety.max_decel_m_s2);
  p.speed_m_s = 1.0;
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(0.0, p, safety, 0.5), -2.0);  // stops, never reverses
}

// Control noise can push a command below the comfortable deceleration: the layer brakes harder
// than that only where its emergency bound asks.
TEST(SafeFollowing, BrakesHarderThanComfortableOnlyForTheBound) {
  const control::SafeFollowing safety;
  const control::Perception free = approaching(10, 200, {spat::LinkColour::green, 0, 20, 20});
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(-7.0, free, safety, 0.5), -safety.decel_m_s2);
  EXPECT_DOUBLE_EQ(control::keep_safe_speed(-3.0, free, safety, 0.5), -3.0);
  control::Perception close = free;
  close.leader = control::Neighbour{6.0, 0.0};
  EXPECT_LT(control::keep_safe_speed(-7.0, close, safety, 0.5), -safety.decel_m_s2);
}

TEST(Spat, CycleContextFromAnyPointOfTheCycle) {
  // Links 0-1 start green together, link 2 (the protected left) earlier: two stages.
  const SignalPlan p = protected_left_plan();
  for (std::size_t phase = 0; phase < p.phases.size(); ++phase) {
    for (double remaining : {0.5, p.phases[phase].duration_s}) {
      const double now = 100.0;
      const auto frame = spat::encode_spat({"C", p, phase, now + remaining}, 1, now);
      const auto through = spat::decode_cycle(frame, 0);
      ASSERT_TRUE(through.has_value()) << phase;
      EXPECT_NEAR(through->cycle_s, 58.0, 1e-9) << phase;
      EXPECT_NEAR(through->green_s, 27.0, 1e-9) << phase;
      EXPECT_NEAR(through->red_s, 28.0, 1e-9) << phase;
      EXPECT_EQ(through->green_stages, 2) << phase;
      const auto left = spat::decode_cycle(frame, 2);
      ASSERT_TRUE(left.has_value());
      EXPECT_NEAR(left->green_s, 7.0, 1e-9);
      EXPECT_NEAR(left->red_s, 48.0, 1e-9);
    }
  }
  const SignalPlan never_changes{{{10, "r"}, {10, "r"}}};
  EXPECT_FALSE(spat::decode_cycle(spat::encode_spat({"C", never_changes, 0, 105}, 1, 100), 0));
  EXPECT_THROW(spat::decode_cycle(spat::encode_spat({"C", p, 0, 105}, 1, 100), 7),
               std::out_of_range);
}

}  // namespace
}  // namespace eco
