#include "training_log.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "common/csv.hpp"
#include "common/files.hpp"

namespace eco::trainer_service {
namespace {

const std::vector<std::string>& columns() {
  static const std::vector<std::string> c = {
      "iteration",      "samples",          "segments",           "mean_return",   "co2_g_per_veh",
      "mean_speed_m_s", "throughput_veh_h", "policy_loss",        "value_loss",    "entropy",
      "approx_kl",      "clip_fraction",    "explained_variance", "actor_trained", "env_steps",
      "decisions",      "env_steps_per_s",  "rollout_wall_s",     "update_wall_s"};
  return c;
}

}  // namespace

TrainingLog::TrainingLog(std::filesystem::path csv_file, std::uint32_t keep_below,
                         int total_iterations)
    : csv_file_(std::move(csv_file)), total_(total_iterations) {
  std::string kept = csv::join_row(columns()) + "\n";
  if (std::filesystem::exists(csv_file_)) {
    const csv::Table old = csv::read_file(csv_file_);
    for (std::size_t r = 0; r < old.size(); ++r) {
      if (old.number(r, "iteration") >= keep_below) break;
      std::vector<std::string> row;
      for (const auto& c : columns()) row.push_back(old.cell(r, c));
      kept += csv::join_row(row) + "\n";
    }
  }
  write_file_atomically(csv_file_, kept);
}

void TrainingLog::record(const training::IterationReport& r, double elapsed_s, int iterations_run) {
  const double wall = r.rollout_wall_s + r.update_wall_s;
  const double steps_per_s = r.rollout_wall_s > 0 ? r.env_steps / r.rollout_wall_s : 0.0;
  const std::vector<double> values = {static_cast<double>(r.iteration),
                                      static_cast<double>(r.ppo.sample_count),
                                      static_cast<double>(r.segments),
                                      r.mean_return,
                                      r.co2_g_per_veh,
                                      r.mean_speed_m_s,
                                      r.throughput_veh_h,
                                      r.ppo.policy_loss,
                                      r.ppo.value_loss,
                                      r.ppo.entropy,
                                      r.ppo.approx_kl,
                                      r.ppo.clip_fraction,
                                      r.ppo.explained_variance,
                                      r.ppo.actor_trained ? 1.0 : 0.0,
                                      static_cast<double>(r.env_steps),
                                      static_cast<double>(r.decisions),
                                      steps_per_s,
                                      r.rollout_wall_s,
                                      r.update_wall_s};
  std::vector<std::string> row;
  for (const double v : values) row.push_back(csv::format_number(v));
  std::ofstream(csv_file_, std::ios::app) << csv::join_row(row) << "\n";

  const int done = static_cast<int>(r.iteration) + 1;
  const double per_iteration = iterations_run > 0 ? elapsed_s / iterations_run : wall;
  const double eta = per_iteration * (total_ - done);
  char line[512];
  std::snprintf(line, sizeof line,
                "iter %4u/%d  return %9.2f  CO2 %7.2f g/veh  speed %5.2f m/s  entropy %6.3f  "
                "KL %8.5f  %s  %7.0f env steps/s  %6.0f samples  ETA %5.0f s",
                r.iteration, total_, r.mean_return, r.co2_g_per_veh, r.mean_speed_m_s,
                r.ppo.entropy, r.ppo.approx_kl,
                r.ppo.actor_trained ? "actor+critic" : "critic only ", steps_per_s,
                static_cast<double>(r.ppo.sample_count), eta);
  std::cout << line << std::endl;
}

}  // namespace eco::trainer_service
