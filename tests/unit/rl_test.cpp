// The eco-driving MDP's pieces that do not need SUMO: the observation layout, how a network
// output becomes a command for MRTL and MTL, and the deterministic learned policy.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "control/nominal_config.hpp"
#include "learn/policy_file.hpp"
#include "learn/ppo_trainer.hpp"
#include "rl/actor.hpp"
#include "rl/observation.hpp"
#include "rl/rollout.hpp"

namespace eco {
namespace {

control::Perception approaching(double v, double d) {
  control::Perception p;
  p.speed_m_s = v;
  p.speed_limit_m_s = 15.0;
  p.distance_to_stop_line_m = d;
  p.lane_length_m = 250.0;
  p.signal = spat::MovementTiming{spat::LinkColour::red, 20.0, 27.0, 20.0};
  p.cycle = spat::CycleContext{60.0, 27.0, 30.0, 2};
  return p;
}

float feature(const Eigen::VectorXf& obs, std::string_view name) {
  for (int i = 0; i < rl::kObservationSize; ++i) {
    if (rl::kObservationFeatures[static_cast<std::size_t>(i)] == name) return obs(i);
  }
  throw std::out_of_range(std::string(name));
}

// The paper's v + w1·e, IntersectionZoo's stop penalty below the threshold, and the time cost.
TEST(Reward, AddsSpeedEmissionStopPenaltyAndTimeCost) {
  rl::RewardWeights w;
  EXPECT_DOUBLE_EQ(rl::step_reward(w, 10.0, 2.0), 10.0 - 7.57 * 2.0);
  w.stop_penalty = 4.0;
  w.stop_threshold_m_s = 2.0;
  EXPECT_DOUBLE_EQ(rl::step_reward(w, 10.0, 2.0), 10.0 - 7.57 * 2.0);  // above the threshold
  EXPECT_DOUBLE_EQ(rl::step_reward(w, 0.5, 1.0), 0.5 - 7.57 - 4.0 * 0.75);
  w.time_cost = 3.0;
  EXPECT_DOUBLE_EQ(rl::step_reward(w, 10.0, 2.0), 10.0 - 7.57 * 2.0 - 3.0);
  EXPECT_DOUBLE_EQ(rl::step_reward(w, 0.5, 1.0), 0.5 - 7.57 - 4.0 * 0.75 - 3.0);
}

TEST(Observation, ScalesFeaturesAndFlagsAbsentNeighbours) {
  control::Perception p = approaching(7.5, 125.0);
  p.leader = control::Neighbour{25.0, 3.0};
  const auto o = rl::observe(p, control::NominalParams{});
  ASSERT_EQ(o.raw.size(), rl::kObservationSize);
  EXPECT_FLOAT_EQ(feature(o.raw, "speed"), 0.5F);
  EXPECT_FLOAT_EQ(feature(o.raw, "distance_to_stop_line"), 0.5F);
  EXPECT_FLOAT_EQ(feature(o.raw, "leader_present"), 1.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "leader_gap"), 0.1F);
  EXPECT_FLOAT_EQ(feature(o.raw, "leader_speed"), 0.2F);
  // An absent follower reads as far away at the ego's speed.
  EXPECT_FLOAT_EQ(feature(o.raw, "follower_present"), 0.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "follower_gap"), 2.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "follower_speed"), 0.5F);
  EXPECT_FLOAT_EQ(feature(o.raw, "signal_red"), 1.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "signal_green"), 0.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "time_to_green"), 20.0F / 60.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "cycle_green"), 27.0F / 60.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "green_stages"), 0.5F);
  // 125 m in 16.7 s < 20 s to green, but the glide would arrive at 5 m/s: stop instead.
  EXPECT_FLOAT_EQ(feature(o.raw, "nominal_glides"), 0.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "nominal_defers"), 1.0F);
  // 170 m at 10 m/s: 17 s < 20 s to green, arriving at 7 m/s: a glide.
  const auto glide = rl::observe(approaching(10.0, 170.0), control::NominalParams{});
  EXPECT_FLOAT_EQ(feature(glide.raw, "nominal_glides"), 1.0F);
  EXPECT_FLOAT_EQ(feature(glide.raw, "nominal_defers"), 0.0F);
}

TEST(Observation, StaysFiniteForInfiniteTimesAndMissingSpat) {
  control::Perception p = approaching(0.0, 3000.0);
  p.signal = spat::MovementTiming{spat::LinkColour::red, std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::infinity()};
  p.cycle.reset();
  const auto o = rl::observe(p, control::NominalParams{});
  EXPECT_TRUE(o.raw.allFinite());
  EXPECT_FLOAT_EQ(feature(o.raw, "distance_to_stop_line"), 2.0F);
  EXPECT_FLOAT_EQ(feature(o.raw, "time_to_green"), 2.0F);
  p.signal.reset();
  const auto blind = rl::observe(p, control::NominalParams{});
  EXPECT_FLOAT_EQ(feature(blind.raw, "signal_unknown"), 1.0F);
  EXPECT_EQ(rl::who_drives(rl::PolicyKind::mtl, p, blind.nominal, control::NominalParams{}),
            rl::Driver::paused);
}

TEST(Actor, MrtlAddsTheResidualToTheNominalWithinTheLimits) {
  const control::NominalParams params;
  control::NominalAction nominal;
  nominal.accel_m_s2 = -1.0;
  const auto d = rl::compose(rl::PolicyKind::mrtl, nominal, 0.5F, 10.0, params);
  EXPECT_DOUBLE_EQ(d.accel_m_s2, -0.5);
  EXPECT_DOUBLE_EQ(d.nominal_m_s2, -1.0);
  EXPECT_DOUBLE_EQ(d.residual_m_s2, 0.5);
  // Beyond the limits the residual is what was applied, not what was asked.
  const auto hard = rl::compose(rl::PolicyKind::mrtl, nominal, -9.0F, 10.0, params);
  EXPECT_DOUBLE_EQ(hard.accel_m_s2, -params.max_decel_m_s2);
  EXPECT_DOUBLE_EQ(hard.residual_m_s2, -params.max_decel_m_s2 + 1.0);
  const auto mtl = rl::compose(rl::PolicyKind::mtl, nominal, 0.5F, 10.0, params);
  EXPECT_DOUBLE_EQ(mtl.accel_m_s2, 0.5);
  EXPECT_DOUBLE_EQ(mtl.nominal_m_s2, 0.0);
  const auto nan = rl::compose(rl::PolicyKind::mtl, nominal, NAN, 10.0, params);
  EXPECT_DOUBLE_EQ(nan.accel_m_s2, -params.max_decel_m_s2);
}

TEST(Actor, UntrainedMrtlDrivesExactlyAsTheNominalAndMtlDoesNot) {
  learn::PpoConfig ppo;
  ppo.actor_hidden = {16, 16};
  ppo.critic_hidden = {16};
  ppo.zero_init_last_actor_layer = true;
  const control::NominalParams params;
  rl::LearnedPolicy mrtl(
      rl::Actor(rl::PolicyKind::mrtl, learn::make_actor(ppo, rl::kObservationSize, 1),
                learn::ObservationNormalizer(rl::kObservationSize), params),
      7);
  EXPECT_EQ(mrtl.name(), "mrtl");
  EXPECT_EQ(mrtl.version(), 7u);
  control::NominalPolicy nominal(params);
  int commanded = 0;
  for (double v : {0.2, 2.0, 8.0, 12.0}) {
    for (double d : {20.0, 80.0, 170.0, 200.0}) {
      const auto p = approaching(v, d);
      const auto decision = mrtl.decide(p);
      const auto expected = nominal.decide(p);
      ASSERT_EQ(decision.has_value(), expected.has_value()) << v << " m/s at " << d << " m";
      if (!decision) continue;
      ++commanded;
      EXPECT_DOUBLE_EQ(decision->accel_m_s2, expected->accel_m_s2);
      EXPECT_DOUBLE_EQ(decision->residual_m_s2, 0.0);
    }
  }
  EXPECT_GT(commanded, 3);
  control::Perception lane_change = approaching(8.0, 80.0);
  lane_change.needs_lane_change = true;
  EXPECT_FALSE(mrtl.decide(lane_change).has_value());  // left to the driver model
  // Where the nominal drives by IDM (queued, or the green out of reach), MRTL leaves the
  // vehicle to its driver model too, as the nominal policy does.
  const auto queued = approaching(0.2, 30.0);
  ASSERT_EQ(control::nominal_action(queued, params).mode, control::NominalMode::idm);
  EXPECT_FALSE(mrtl.decide(queued).has_value());
  const auto queued_nominal = control::nominal_action(queued, params);
  EXPECT_EQ(rl::who_drives(rl::PolicyKind::mrtl, queued, queued_nominal, params),
            rl::Driver::model);
  EXPECT_EQ(rl::who_drives(rl::PolicyKind::mtl, queued, queued_nominal, params),
            rl::Driver::learner);
  // With the nominal commanding its IDM mode while the AV moves, the residual acts there too.
  const auto out_of_reach = approaching(8.0, 20.0);
  ASSERT_EQ(control::nominal_action(out_of_reach, params).mode, control::NominalMode::idm);
  EXPECT_FALSE(mrtl.decide(out_of_reach).has_value());
  control::NominalParams moving = params;
  moving.commands_moving_idm = true;
  EXPECT_EQ(rl::who_drives(rl::PolicyKind::mrtl, out_of_reach,
                           control::nominal_action(out_of_reach, moving), moving),
            rl::Driver::learner);
  EXPECT_EQ(rl::who_drives(rl::PolicyKind::mrtl, queued, queued_nominal, moving),
            rl::Driver::model);

  ppo.zero_init_last_actor_layer = false;
  rl::LearnedPolicy mtl(
      rl::Actor(rl::PolicyKind::mtl, learn::make_actor(ppo, rl::kObservationSize, 1),
                learn::ObservationNormalizer(rl::kObservationSize), params),
      0);
  const auto a = mtl.decide(approaching(8.0, 80.0));
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->nominal_m_s2, 0.0);
}

TEST(Actor, RefusesAPolicyTrainedOnAnotherNominalController) {
  learn::PpoConfig ppo;
  ppo.actor_hidden = {8};
  learn::PolicyBundle bundle{"mrtl",
                             3,
                             learn::make_actor(ppo, rl::kObservationSize, 1),
                             std::nullopt,
                             learn::ObservationNormalizer(rl::kObservationSize),
                             "",
                             ""};
  control::NominalParams trained;
  // Not recorded (files written before it was): accepted as it is.
  EXPECT_NO_THROW(rl::Actor::from_bundle(bundle, trained));
  bundle.nominal = control::describe_nominal(trained);
  EXPECT_NO_THROW(rl::Actor::from_bundle(bundle, trained));
  control::NominalParams here = trained;
  here.idm.time_headway_s = 0.8;
  here.reachable_green = true;
  try {
    rl::Actor::from_bundle(bundle, here);
    FAIL() << "a policy ran on another nominal controller";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("idm.tau_s: 0.6, here 0.8"), std::string::npos) << what;
    EXPECT_NE(what.find("target_green: next, here reachable"), std::string::npos) << what;
  }
  EXPECT_EQ(control::nominal_differences(bundle.nominal, control::describe_nominal(trained)), "");
  EXPECT_EQ(control::nominal_differences("idm.tau_s=1\n", "idm.tau_s=1\nstep_s=0.5\n"),
            "step_s: (none), here 0.5");
  // Who drives in IDM mode matters to a residual, which acts wherever the nominal commands, and
  // not to a policy from scratch, which observes and does the same either way.
  control::NominalParams commanding = trained;
  commanding.commands_moving_idm = true;
  EXPECT_THROW(rl::Actor::from_bundle(bundle, commanding), std::invalid_argument);
  bundle.kind = "mtl";
  EXPECT_NO_THROW(rl::Actor::from_bundle(bundle, commanding));
  EXPECT_THROW(rl::Actor::from_bundle(bundle, here), std::invalid_argument);
}

TEST(Actor, RefusesANetworkOfTheWrongShape) {
  learn::PpoConfig ppo;
  ppo.actor_hidden = {8};
  EXPECT_THROW(rl::Actor(rl::PolicyKind::mrtl, learn::make_actor(ppo, 5, 1),
                         learn::ObservationNormalizer(5), {}),
               std::invalid_argument);
  EXPECT_THROW(rl::parse_policy_kind("ppo"), std::invalid_argument);
}

}  // namespace
}  // namespace eco
