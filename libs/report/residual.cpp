#include "report/residual.hpp"

#include <cmath>
#include <map>
#include <utility>

#include "common/csv.hpp"
#include "report/format.hpp"
#include "report/table1.hpp"

namespace eco::report {
namespace {

const std::vector<Metric>& residual_metrics() {
  static const std::vector<Metric> metrics = {Metric::co2, Metric::speed, Metric::throughput};
  return metrics;
}

std::string interval(double lo, double hi) { return "[" + pct(lo) + ", " + pct(hi) + "]"; }

}  // namespace

std::vector<ResidualRow> residual_rows(const std::string& set, const std::vector<Paired>& pairs,
                                       const PairFilter& keep, const BootstrapOptions& bootstrap) {
  std::vector<ResidualRow> rows;
  for (const double penetration : table1_penetrations()) {
    const PairFilter at = [&](const Paired& p) {
      return std::abs(p.method.row.penetration - penetration) < 1e-9 && (!keep || keep(p));
    };
    for (const Metric metric : residual_metrics()) {
      rows.push_back(
          {set, penetration, metric, metric_change(pairs, metric, at, false, bootstrap)});
    }
  }
  return rows;
}

std::string residual_markdown(const std::vector<ResidualRow>& rows) {
  std::string md = markdown_header({"scenarios", "AVs", "n", "CO2 per scenario [95 %]", "pooled",
                                    "CO2 lower", "speed", "throughput"});
  // Rows arrive metric by metric within each set and penetration; one line holds all three.
  std::vector<std::pair<std::string, double>> order;
  std::map<std::pair<std::string, double>, std::map<Metric, ChangeStats>> cells;
  for (const auto& r : rows) {
    const auto key = std::make_pair(r.set, r.penetration);
    if (!cells.contains(key)) order.push_back(key);
    cells[key][r.metric] = r.stats;
  }
  for (const auto& key : order) {
    const auto& c = cells.at(key);
    const ChangeStats& co2 = c.at(Metric::co2);
    const ChangeStats& speed = c.at(Metric::speed);
    const ChangeStats& thr = c.at(Metric::throughput);
    md += markdown_row({key.first, fixed(100.0 * key.second, 0) + " %", std::to_string(co2.n),
                        pct(co2.mean_pct) + " " + interval(co2.mean_lo, co2.mean_hi),
                        pct(co2.pooled_pct), fixed(100.0 * co2.share_improved, 1) + " %",
                        pct(speed.mean_pct) + " " + interval(speed.mean_lo, speed.mean_hi),
                        pct(thr.mean_pct) + " " + interval(thr.mean_lo, thr.mean_hi)});
  }
  return md;
}

std::string residual_csv(const std::vector<ResidualRow>& rows) {
  std::string out = std::string("set,penetration,metric,") + kChangeCsvColumns + "\n";
  for (const auto& r : rows) {
    std::vector<std::string> row = {r.set, csv_number(r.penetration), info(r.metric).name};
    for (auto& cell : change_csv_cells(r.stats)) row.push_back(std::move(cell));
    out += csv::join_row(row) + "\n";
  }
  return out;
}

}  // namespace eco::report
