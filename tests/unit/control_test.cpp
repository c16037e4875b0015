#include <gtest/gtest.h>

#include <cmath>

#include "control/idm.hpp"
#include "control/nominal.hpp"
#include "control/policy.hpp"
#include "spat/signal_plan.hpp"

namespace eco {
namespace {

// Link 0: 27 s green, 3 s yellow, 30 s red.
spat::SignalPlan plan() { return {{{27, "G"}, {3, "y"}, {2, "r"}, {26, "r"}, {2, "r"}}}; }

TEST(SignalPlan, TimingDuringGreen) {
  const auto t = spat::movement_timing(plan(), 0, 10.0, 0);
  EXPECT_EQ(t.colour, spat::LinkColour::green);
  EXPECT_EQ(t.time_to_green_s, 0.0);
  EXPECT_EQ(t.green_duration_s, 10.0);  // what is left of it
  EXPECT_EQ(t.time_to_change_s, 10.0);
}

TEST(SignalPlan, TimingDuringYellowAndRed) {
  const auto y = spat::movement_timing(plan(), 1, 1.0, 0);
  EXPECT_EQ(y.colour, spat::LinkColour::yellow);
  EXPECT_EQ(y.time_to_green_s, 1.0 + 30.0);
  EXPECT_EQ(y.green_duration_s, 27.0);
  const auto r = spat::movement_timing(plan(), 3, 5.0, 0);  // red phases merge
  EXPECT_EQ(r.colour, spat::LinkColour::red);
  EXPECT_EQ(r.time_to_green_s, 7.0);
  EXPECT_EQ(r.time_to_change_s, 7.0);
}

TEST(SignalPlan, NeverGreenAndBadIndices) {
  const spat::SignalPlan red{{{10, "r"}, {10, "r"}}};
  EXPECT_TRUE(std::isinf(spat::movement_timing(red, 0, 3, 0).time_to_green_s));
  EXPECT_THROW(spat::movement_timing(plan(), 9, 1, 0), std::out_of_range);
  EXPECT_THROW(spat::movement_timing(plan(), 0, 1, 4), std::out_of_range);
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
  // 100 m at 10 m/s: T_I = 10 s; green now for 20 s: arrives in green, may not slow down.
  const auto a = control::nominal_action(approaching(10, 100, {spat::LinkColour::green, 0, 20, 20}),
                                         control::NominalParams{});
  EXPECT_EQ(a.mode, control::NominalMode::keep_speed);
  EXPECT_GE(a.accel_m_s2, 0.0);
}

TEST(Nominal, GlidesToArriveAtGreen) {
  // 100 m at 10 m/s: T_I = 10 s, green starts in 20 s: glide at d / T_G = 5 m/s.
  const control::NominalParams params;
  const auto a = control::nominal_action(approaching(10, 100, red_for(20)), params);
  EXPECT_EQ(a.mode, control::NominalMode::glide);
  EXPECT_DOUBLE_EQ(a.target_speed_m_s, 5.0);
  EXPECT_DOUBLE_EQ(a.accel_m_s2, -params.max_decel_m_s2);  // 5 m/s lost in one step is too much
  // Slower than that already, it is not sped up past d / T_G.
  const auto slow = control::nominal_action(approaching(4, 100, red_for(20)), params);
  EXPECT_EQ(slow.mode, control::NominalMode::keep_speed);
  EXPECT_LE(4 + slow.accel_m_s2 * params.step_s, 5.0 + 1e-12);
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
  EXPECT_TRUE(policy.acceleration(approaching(10, 100, red_for(20))).has_value());
}

TEST(Nominal, NeverClosesInFasterThanIdm) {
  control::Perception p = approaching(10, 100, {spat::LinkColour::green, 0, 20, 20});
  p.leader = control::Neighbour{6.0, 0.0};  // stopped car 6 m ahead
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

}  // namespace
}  // namespace eco
