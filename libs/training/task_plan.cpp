#include "training/task_plan.hpp"

#include <cmath>
#include <stdexcept>

#include "common/rng.hpp"

namespace eco::training {

TaskPlan::TaskPlan(const std::vector<scenario::ScenarioEntry>& catalog, double penetration,
                   std::uint64_t seed, int slots)
    : seed_(seed), slots_(slots) {
  for (const auto& e : catalog) {
    if (e.split == "train" && std::abs(e.penetration - penetration) < 1e-9) entries_.push_back(e);
  }
  if (entries_.empty()) {
    throw std::runtime_error("the catalog has no training scenario at penetration " +
                             std::to_string(penetration));
  }
}

std::vector<TaskSpec> TaskPlan::iteration(std::uint32_t iteration) const {
  std::vector<TaskSpec> tasks;
  for (int slot = 0; slot < slots_; ++slot) {
    const std::uint64_t index = static_cast<std::uint64_t>(iteration) * slots_ + slot;
    Rng rng(derive_seed(seed_, "task", index));
    const auto& e = entries_[static_cast<std::size_t>(
        rng.uniform_int(0, static_cast<long>(entries_.size()) - 1))];
    TaskSpec t;
    t.task_id = static_cast<std::uint32_t>(index);
    t.version = iteration;
    t.scenario_id = e.scenario_id;
    t.net_file = e.net_file;
    t.route_file = e.route_file;
    t.approach_edge = e.approach_edge;
    t.sumo_seed = static_cast<int>(rng.uniform_int(1, 1'000'000));
    t.sampler_seed = derive_seed(seed_, "sampler", index);
    tasks.push_back(std::move(t));
  }
  return tasks;
}

}  // namespace eco::training
