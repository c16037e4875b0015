#include "report/noise_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <regex>
#include <stdexcept>
#include <tuple>

#include "common/csv.hpp"
#include "report/format.hpp"

namespace eco::report {

const std::vector<SweepAxis>& sweep_axes() {
  static const std::vector<SweepAxis> a = {
      {"sigma2", "control noise variance σ² ((m/s²)²)", "noise-control"},
      {"bias_mean", "bias noise mean μ (m/s²), variance 0.3", "noise-bias"},
      {"spat_delay", "SPaT delay (ticks of 0.5 s)", "noise-spat-delay"},
      {"spat_loss", "SPaT message loss probability", "noise-spat-loss"}};
  return a;
}

std::vector<SweepPoint> read_sweeps(const std::filesystem::path& dir, const ResultsFile& idm,
                                    const BootstrapOptions& bootstrap) {
  std::vector<SweepPoint> points;
  if (!std::filesystem::is_directory(dir)) return points;
  const std::regex name(
      R"(([a-z]+)-(none|sigma2|bias_mean|spat_delay|spat_loss)-(-?[0-9.]+)\.csv)");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".csv") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    std::smatch m;
    const std::string base = file.filename().string();
    if (!std::regex_match(base, m, name)) {
      throw std::runtime_error(file.string() +
                               ": a sweep file is named METHOD-AXIS-LEVEL.csv with AXIS one of "
                               "none, sigma2, bias_mean, spat_delay, spat_loss");
    }
    const ResultsFile results = read_results(file, m[1].str());
    const auto pairs = pair_with_baseline(results, idm, /*subset=*/true);
    SweepPoint p;
    p.axis = m[2].str();
    p.level = std::stod(m[3].str());
    p.method = results.method;
    p.change = metric_change(pairs, Metric::co2, {}, false, bootstrap);
    double sum = 0.0, idm_sum = 0.0;
    for (const auto& pair : pairs) {
      const double a = value(pair.method, Metric::co2), b = value(pair.baseline, Metric::co2);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      sum += a;
      idm_sum += b;
      ++p.scenarios;
    }
    p.co2_g_per_veh = sum / static_cast<double>(p.scenarios);
    p.idm_co2_g_per_veh = idm_sum / static_cast<double>(p.scenarios);
    points.push_back(p);
  }
  // By method, then axis in the figures' order (the unimpaired run first), then level.
  const auto rank = [](const std::string& axis) {
    for (std::size_t i = 0; i < sweep_axes().size(); ++i) {
      if (sweep_axes()[i].name == axis) return static_cast<int>(i);
    }
    return -1;  // none
  };
  std::stable_sort(points.begin(), points.end(), [&](const SweepPoint& a, const SweepPoint& b) {
    return std::make_tuple(a.method, rank(a.axis), a.level) <
           std::make_tuple(b.method, rank(b.axis), b.level);
  });
  return points;
}

std::string sweep_csv(const std::vector<SweepPoint>& points, const std::string& axis) {
  std::string out =
      "axis,level,method,scenarios,co2_g_per_veh,idm_co2_g_per_veh,co2_change_mean_pct,"
      "co2_change_pooled_pct,co2_change_mean_lo_pct,co2_change_mean_hi_pct\n";
  std::vector<SweepPoint> rows;
  for (const auto& p : points) {
    if (p.axis == axis || p.axis == "none") rows.push_back(p);
  }
  std::sort(rows.begin(), rows.end(), [](const SweepPoint& a, const SweepPoint& b) {
    return std::tie(a.method, a.level) < std::tie(b.method, b.level);
  });
  for (const auto& p : rows) {
    out += csv::join_row({axis, csv_number(p.level), p.method, std::to_string(p.scenarios),
                          csv_number(p.co2_g_per_veh), csv_number(p.idm_co2_g_per_veh),
                          csv_number(p.change.mean_pct), csv_number(p.change.pooled_pct),
                          csv_number(p.change.mean_lo), csv_number(p.change.mean_hi)}) +
           "\n";
  }
  return out;
}

}  // namespace eco::report
