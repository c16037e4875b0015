// The impairments of the robustness runs: control and bias noise on AV accelerations, and the
// SPaT channel's delay and loss as the in-process evaluation applies them.
#include <gtest/gtest.h>

#include <cmath>

#include "control/control_noise.hpp"
#include "spat/impairments.hpp"

namespace eco {
namespace {

TEST(ControlNoise, OffByDefaultAndReadFromConfig) {
  const auto none = control::read_control_noise(config::load_text("{}", "t.yaml"));
  EXPECT_FALSE(none.active());
  const auto p = control::read_control_noise(
      config::load_text("sigma2: 0.5\nbias_mean: -0.2\nbias_variance: 0.3\nseed: 4\n", "t.yaml"));
  EXPECT_TRUE(p.active());
  EXPECT_EQ(p.sigma2, 0.5);
  EXPECT_EQ(p.bias_mean, -0.2);
  EXPECT_EQ(p.bias_variance, 0.3);
  EXPECT_THROW(control::read_control_noise(config::load_text("sigma: 1\n", "t.yaml")),
               config::ConfigError);
  EXPECT_THROW(control::read_control_noise(config::load_text("sigma2: -1\n", "t.yaml")),
               config::ConfigError);
}

TEST(ControlNoise, ControlNoiseHasTheConfiguredVarianceAndReplays) {
  control::ControlNoiseParams p;
  p.sigma2 = 0.5;
  control::ControlNoise a(p, "a0001-p20", 0), b(p, "a0001-p20", 0), other(p, "a0001-p20", 1);
  double sum = 0, sq = 0;
  bool differs = false;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = a.perturb("av.1", 1.0) - 1.0;
    EXPECT_EQ(x + 1.0, b.perturb("av.1", 1.0));  // same episode, same draws
    differs = differs || other.perturb("av.1", 1.0) != x + 1.0;
    sum += x;
    sq += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(sq / n, 0.5, 0.02);
}

TEST(ControlNoise, BiasIsDrawnOncePerVehicle) {
  control::ControlNoiseParams p;
  p.bias_mean = 0.4;
  p.bias_variance = 0.3;
  control::ControlNoise noise(p, "s", 0);
  const double first = noise.perturb("av.1", 0.0);
  // No control noise: a vehicle keeps its bias at every command.
  for (int i = 0; i < 10; ++i) EXPECT_EQ(noise.perturb("av.1", 0.0), first);
  // Biases across vehicles: mean μ and variance 0.3.
  double sum = 0, sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double b = noise.perturb("v" + std::to_string(i), 0.0);
    sum += b;
    sq += (b - 0.4) * (b - 0.4);
  }
  EXPECT_NEAR(sum / n, 0.4, 0.02);
  EXPECT_NEAR(sq / n, 0.3, 0.02);
  // A vehicle's bias does not depend on which vehicles were seen before it.
  control::ControlNoise fresh(p, "s", 0);
  EXPECT_EQ(fresh.perturb("v17", 0.0), noise.perturb("v17", 0.0));
}

spat::SpatFrame frame(std::uint64_t tick) {
  spat::SpatFrame f;
  f.intersection_id = "C";
  f.tick = tick;
  f.timestamp_s = 0.5 * static_cast<double>(tick);
  return f;
}

TEST(SpatImpairments, DelayedFramesDescribeAnEarlierTick) {
  spat::Impairments imp;
  imp.delay_ticks = 3;
  spat::ImpairedReceiver link(imp);
  for (std::uint64_t t = 0; t < 3; ++t) {
    link.broadcast({{"C", frame(t)}}, t);
    EXPECT_TRUE(link.received().empty()) << "nothing arrives before the delay has passed";
  }
  for (std::uint64_t t = 3; t < 10; ++t) {
    link.broadcast({{"C", frame(t)}}, t);
    const auto& got = link.received().at("C");
    EXPECT_EQ(got.timestamp_s, 0.5 * static_cast<double>(t - 3));  // the state of tick t − 3
    EXPECT_EQ(got.tick, t);                                        // sent now
  }
}

TEST(SpatImpairments, LostFramesLeaveThePreviousOne) {
  spat::Impairments imp;
  imp.drop_probability = 0.5;
  imp.seed = 3;
  spat::ImpairedReceiver link(imp);
  int lost = 0;
  double last = -1.0;
  for (std::uint64_t t = 0; t < 400; ++t) {
    link.broadcast({{"C", frame(t)}}, t);
    if (link.received().empty()) continue;
    const double got = link.received().at("C").timestamp_s;
    if (got != 0.5 * static_cast<double>(t)) {
      ++lost;
      EXPECT_EQ(got, last);  // kept from an earlier tick
    }
    last = got;
  }
  EXPECT_GT(lost, 150);
  EXPECT_LT(lost, 250);
  // Same seed, same losses.
  spat::ImpairedReceiver again(imp);
  spat::ImpairedReceiver first(imp);
  for (std::uint64_t t = 0; t < 50; ++t) {
    first.broadcast({{"C", frame(t)}}, t);
    again.broadcast({{"C", frame(t)}}, t);
    EXPECT_EQ(first.received().size(), again.received().size());
    if (!first.received().empty()) {
      EXPECT_EQ(first.received().at("C").timestamp_s, again.received().at("C").timestamp_s);
    }
  }
}

TEST(SpatImpairments, ReadWithEcoSpatsKeys) {
  const auto i = spat::read_impairments(
      config::load_text("delay_ticks: 4\ndrop_probability: 0.1\ntiming_noise_s: 0.5\n", "s.yaml"));
  EXPECT_EQ(i.delay_ticks, 4);
  EXPECT_TRUE(i.active());
  EXPECT_FALSE(spat::read_impairments(config::load_text("{}", "s.yaml")).active());
  EXPECT_THROW(spat::read_impairments(config::load_text("drop_probability: 2\n", "s.yaml")),
               config::ConfigError);
}

}  // namespace
}  // namespace eco
