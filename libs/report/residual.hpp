#pragma once
// What the learned residual adds: MRTL against the nominal controller it corrects, paired
// scenario by scenario (the nominal controller as the baseline), per penetration. Table 1 sets
// both against IDM; their difference there is not a paired test, this is.
#include <string>
#include <vector>

#include "report/comparison.hpp"

namespace eco::report {

struct ResidualRow {
  std::string set;  // all, train, test, out-of-range
  double penetration = 0.0;
  Metric metric = Metric::co2;
  ChangeStats stats;
};

// `pairs`: MRTL's results paired with the nominal controller's (pair_with_baseline(mrtl,
// nominal)); rows for CO2, speed and throughput at each of Table 1's penetrations, over the
// pairs `keep` selects.
std::vector<ResidualRow> residual_rows(const std::string& set, const std::vector<Paired>& pairs,
                                       const PairFilter& keep, const BootstrapOptions& bootstrap);

// One line per set and penetration: each metric's per-scenario change with its interval, the
// pooled change and the share of scenarios MRTL improved.
std::string residual_markdown(const std::vector<ResidualRow>& rows);
std::string residual_csv(const std::vector<ResidualRow>& rows);

}  // namespace eco::report
