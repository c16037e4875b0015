#pragma once
// One row of eco-eval's results: a scenario, a method and a seed with the episode's metrics.
#include <string>
#include <vector>

#include "scenario/catalog.hpp"
#include "sumo/episode.hpp"

namespace eco::eval {

struct EvalRow {
  scenario::ScenarioEntry scenario;
  std::string method;
  int seed = 0;
  sumo::EpisodeResult episode;
};

const std::vector<std::string>& result_columns();
std::vector<std::string> result_fields(const EvalRow& row);

}  // namespace eco::eval
