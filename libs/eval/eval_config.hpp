#pragma once
// configs/eval/*.yaml: the episode timing and the emission fleet mapping of an evaluation, and
// the optional impairments of the robustness study (control noise, impaired SPaT).
#include <filesystem>
#include <string>
#include <vector>

#include "control/control_noise.hpp"
#include "control/nominal.hpp"
#include "spat/impairments.hpp"
#include "sumo/episode.hpp"

namespace eco::eval {

struct EvalConfig {
  sumo::EpisodeTiming timing;
  // `episode:`; the drivers' model of sumo::EpisodeSpec, whose default it keeps.
  bool permissive_stop_bound = sumo::EpisodeSpec{}.permissive_stop_bound;
  // `episode.signals`: `planned` (the default) or `approach_green`, the signal-free reference.
  bool approach_green = false;
  std::filesystem::path fleet_config;  // absolute
  control::NominalParams nominal;
  control::ControlNoiseParams control_noise;  // `control_noise:`; absent: none
  spat::Impairments spat_impairments;         // `spat_impairments:`; absent: none
  double emergency_decel_m_s2 = 4.5;          // `safety:`: braking beyond it is counted
  std::filesystem::path source;
};

// `overrides`: `dotted.key=value` from the command line (eco-eval --set), validated like the
// file's own values.
EvalConfig load_eval_config(const std::filesystem::path& file,
                            const std::vector<std::string>& overrides = {});

// The config's episode settings (timing, the drivers' model, the signals, what counts as
// emergency braking) into `spec`, the same for every way an episode is run.
void apply_episode_settings(const EvalConfig& config, sumo::EpisodeSpec& spec);

}  // namespace eco::eval
