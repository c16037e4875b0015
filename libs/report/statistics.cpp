#include "report/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/rng.hpp"

namespace eco::report {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

namespace {
struct Estimates {
  double mean_pct;
  double pooled_pct;
};

Estimates estimate(const std::vector<double>& m, const std::vector<double>& b,
                   const std::vector<std::size_t>& pick) {
  double change_sum = 0.0, m_sum = 0.0, b_sum = 0.0;
  for (const std::size_t i : pick) {
    change_sum += 100.0 * (m[i] - b[i]) / b[i];
    m_sum += m[i];
    b_sum += b[i];
  }
  return {change_sum / static_cast<double>(pick.size()), 100.0 * (m_sum - b_sum) / b_sum};
}
}  // namespace

ChangeStats change_stats(const std::vector<double>& m, const std::vector<double>& b,
                         bool lower_is_better, const BootstrapOptions& bootstrap) {
  if (m.size() != b.size()) throw std::invalid_argument("change_stats: unpaired inputs");
  ChangeStats s;
  s.n = m.size();
  if (s.n == 0) {
    s.mean_pct = s.mean_lo = s.mean_hi = s.pooled_pct = s.pooled_lo = s.pooled_hi = s.median_pct =
        s.share_improved = std::nan("");
    return s;
  }
  std::vector<double> changes;
  std::size_t improved = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    if (!(b[i] > 0.0)) throw std::invalid_argument("change_stats: a baseline is not positive");
    changes.push_back(100.0 * (m[i] - b[i]) / b[i]);
    if (lower_is_better ? m[i] < b[i] : m[i] > b[i]) ++improved;
  }
  std::vector<std::size_t> all(s.n);
  std::iota(all.begin(), all.end(), 0);
  const Estimates point = estimate(m, b, all);
  s.mean_pct = point.mean_pct;
  s.pooled_pct = point.pooled_pct;
  s.median_pct = median(changes);
  s.share_improved = static_cast<double>(improved) / static_cast<double>(s.n);

  // Scenarios drawn with replacement, the same draws for both estimates.
  Rng rng(bootstrap.seed);
  std::vector<double> means, pooled;
  std::vector<std::size_t> pick(s.n);
  for (int r = 0; r < bootstrap.resamples; ++r) {
    for (auto& p : pick)
      p = static_cast<std::size_t>(rng.uniform_int(0, static_cast<long>(s.n) - 1));
    const Estimates e = estimate(m, b, pick);
    means.push_back(e.mean_pct);
    pooled.push_back(e.pooled_pct);
  }
  s.mean_lo = quantile(means, 0.025);
  s.mean_hi = quantile(means, 0.975);
  s.pooled_lo = quantile(pooled, 0.025);
  s.pooled_hi = quantile(pooled, 0.975);
  return s;
}

}  // namespace eco::report
