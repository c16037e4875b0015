#pragma once
// Relative change of a method against a baseline over paired scenarios, formed both ways: per
// scenario then averaged (each scenario weighs the same), and pooled (the change of the summed
// values, so busy scenarios weigh more) — the paper does not say which it used. Each comes with a
// 95 % percentile bootstrap interval over scenarios.
#include <cstdint>
#include <vector>

namespace eco::report {

struct BootstrapOptions {
  int resamples = 2000;
  std::uint64_t seed = 1;
};

struct ChangeStats {
  std::size_t n = 0;      // paired scenarios counted
  double mean_pct = 0.0;  // mean over scenarios of 100 (m − b) / b
  double mean_lo = 0.0, mean_hi = 0.0;
  double pooled_pct = 0.0;  // 100 (Σm − Σb) / Σb
  double pooled_lo = 0.0, pooled_hi = 0.0;
  double median_pct = 0.0;      // median of the per-scenario changes
  double share_improved = 0.0;  // scenarios strictly better than the baseline, 0..1
};

// `method[i]` and `baseline[i]` belong to scenario i; baselines must be positive. An empty input
// gives n = 0 and NaN everywhere.
ChangeStats change_stats(const std::vector<double>& method, const std::vector<double>& baseline,
                         bool lower_is_better, const BootstrapOptions& bootstrap = {});

double median(std::vector<double> values);
// Linear interpolation between closest ranks (R's type 7); `q` in [0, 1].
double quantile(std::vector<double> values, double q);

}  // namespace eco::report
