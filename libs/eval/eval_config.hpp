#pragma once
// configs/eval/*.yaml: the episode timing and the emission fleet mapping of an evaluation.
#include <filesystem>

#include "control/nominal.hpp"
#include "sumo/episode.hpp"

namespace eco::eval {

struct EvalConfig {
  sumo::EpisodeTiming timing;
  std::filesystem::path fleet_config;  // absolute
  control::NominalParams nominal;
  std::filesystem::path source;
};

EvalConfig load_eval_config(const std::filesystem::path& file);

}  // namespace eco::eval
