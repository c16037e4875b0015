#include "scenario/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "common/rng.hpp"

namespace eco::scenario {
namespace {

// Uniform draw rounded to a grid step, kept inside the interval (rounding may not leave it).
double draw(Rng& rng, Interval range, double step) {
  const double x = std::round(rng.uniform(range.min, range.max) / step) * step;
  return std::clamp(x, range.min, range.max);
}

long draw_whole(Rng& rng, Interval range) {
  return rng.uniform_int(std::lround(range.min), std::lround(range.max));
}

}  // namespace

ApproachContext sample_approach(const SuiteConfig& suite, int index) {
  Rng rng(derive_seed(suite.seed, "approach-context", static_cast<std::uint64_t>(index)));
  const ContextRanges& c = suite.context;
  ApproachContext a;
  a.index = index;
  char id[16];
  std::snprintf(id, sizeof id, "a%04d", index + 1);
  a.id = id;
  a.lane_length_m = draw(rng, c.lane_length_m, 1.0);
  a.inflow_veh_h = draw(rng, c.inflow_veh_h, 1.0);
  a.speed_limit_m_s = draw(rng, c.speed_limit_m_s, 0.01);
  a.lanes = static_cast<int>(draw_whole(rng, c.lanes));
  a.green_s = static_cast<double>(draw_whole(rng, c.green_s));
  a.red_s = static_cast<double>(draw_whole(rng, c.red_s));
  const long pick = rng.uniform_int(0, static_cast<long>(c.left_turns.size()) - 1);
  a.left_turn = c.left_turns[static_cast<std::size_t>(pick)];
  return a;
}

std::vector<ApproachContext> sample_approaches(const SuiteConfig& suite, int count) {
  std::vector<ApproachContext> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) out.push_back(sample_approach(suite, i));
  return out;
}

std::vector<bool> test_split(const SuiteConfig& suite) {
  const auto n = static_cast<std::size_t>(suite.approaches);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(derive_seed(suite.seed, "test-split"));
  for (std::size_t i = n; i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.uniform_int(0, static_cast<long>(i) - 1));
    std::swap(order[i - 1], order[j]);
  }
  const auto held_out = static_cast<std::size_t>(std::lround(suite.test_fraction * n));
  std::vector<bool> is_test(n, false);
  for (std::size_t k = 0; k < held_out; ++k) is_test[order[k]] = true;
  return is_test;
}

}  // namespace eco::scenario
