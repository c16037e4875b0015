#pragma once
// Which episodes an iteration rolls out: drawn from the training split of the catalog at the
// run's penetration, with every seed derived from the run's seed, the iteration and the slot.
// The trainer decides all of it, so a batch does not depend on which worker ran which task, and
// a resumed run draws exactly what the uninterrupted one would have.
#include <cstdint>
#include <string>
#include <vector>

#include "scenario/catalog.hpp"

namespace eco::training {

struct TaskSpec {
  std::uint32_t task_id = 0;  // unique within the run: iteration * slots + slot
  std::uint32_t version = 0;  // the policy version it must be rolled out with
  std::string scenario_id;
  std::filesystem::path net_file, route_file;
  std::string approach_edge;
  int sumo_seed = 0;
  std::uint64_t sampler_seed = 0;
};

class TaskPlan {
 public:
  // Throws std::runtime_error if the catalog has no training scenario at this penetration.
  TaskPlan(const std::vector<scenario::ScenarioEntry>& catalog, double penetration,
           std::uint64_t seed, int slots);
  std::vector<TaskSpec> iteration(std::uint32_t iteration) const;
  std::size_t scenario_count() const { return entries_.size(); }

 private:
  std::vector<scenario::ScenarioEntry> entries_;
  std::uint64_t seed_;
  int slots_;
};

}  // namespace eco::training
