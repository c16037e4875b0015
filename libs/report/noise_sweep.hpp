#pragma once
// The robustness sweeps (Figure 4 of the paper, and impaired SPaT): results files named
// `<method>-<axis>-<level>.csv` in the results folder's `noise/`, each a run of eco-eval with one
// impairment at one level on the same subset of scenarios; `<method>-none-0.csv` is the same
// subset without impairment, the level 0 of every axis.
#include <filesystem>
#include <string>
#include <vector>

#include "report/comparison.hpp"

namespace eco::report {

struct SweepAxis {
  std::string name;    // as in file names: sigma2, bias_mean, spat_delay, spat_loss
  std::string label;   // the plot's axis label
  std::string figure;  // the CSV and PNG stem in the report folder
};
const std::vector<SweepAxis>& sweep_axes();

struct SweepPoint {
  std::string axis;
  double level = 0.0;
  std::string method;
  std::size_t scenarios = 0;
  double co2_g_per_veh = 0.0;      // mean over the scenarios, this method
  double idm_co2_g_per_veh = 0.0;  // the same scenarios under IDM
  ChangeStats change;              // versus IDM on those scenarios
};

// Every sweep file of `noise_dir`, paired with the IDM results (which must cover its
// scenarios); throws naming a file whose name does not follow the pattern.
std::vector<SweepPoint> read_sweeps(const std::filesystem::path& noise_dir, const ResultsFile& idm,
                                    const BootstrapOptions& bootstrap);

std::string sweep_csv(const std::vector<SweepPoint>& points, const std::string& axis);

}  // namespace eco::report
