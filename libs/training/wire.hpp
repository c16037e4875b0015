#pragma once
// The training topics' samples and the trainer's and workers' own types, both ways. What comes
// off the wire is validated here: a bad sample is refused with a message, never half-used.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "idl/training.h"
#include "learn/rollout_batch.hpp"
#include "training/task_plan.hpp"

namespace eco::training {

class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

eco_msgs::training::RolloutTask task_message(const std::string& run_id,
                                             const std::string& worker_id, const TaskSpec& task);
TaskSpec task_from_message(const eco_msgs::training::RolloutTask& message);

// What a worker reports of an episode besides its transitions. The trip means are NaN when no
// counted trip finished (a short training episode).
struct EpisodeSummary {
  double co2_g_per_vehicle = 0.0;
  double mean_speed_m_s = 0.0;
  double throughput_veh_h = 0.0;
  std::uint64_t env_steps = 0;
  std::uint64_t decisions = 0;
  double wall_s = 0.0;
};

struct TaskResult {
  std::uint32_t task_id = 0;
  std::uint32_t version = 0;
  std::string worker_id;
  learn::RolloutBatch batch;
  EpisodeSummary summary;
};

std::vector<eco_msgs::training::RolloutChunk> chunk_messages(const std::string& run_id,
                                                             const TaskResult& result,
                                                             std::size_t chunk_floats);

// Collects chunks into whole task results for one run. A chunk of another run, a stale version
// or an inconsistent count is refused (WireError); a task's chunks from a second worker (a task
// that was reassigned) replace none of the first's: the first complete set wins.
class ChunkAssembler {
 public:
  explicit ChunkAssembler(std::string run_id) : run_id_(std::move(run_id)) {}
  // The task's result once its last chunk arrived; throws WireError for a bad chunk.
  std::optional<TaskResult> add(const eco_msgs::training::RolloutChunk& chunk,
                                std::uint32_t expected_version);
  // Forgets a task's partial chunks (its worker died, or the task was reassigned).
  void drop(std::uint32_t task_id, const std::string& worker_id);
  void clear() { partial_.clear(); }

 private:
  struct Partial {
    std::uint32_t count = 0;
    std::map<std::uint32_t, std::vector<float>> chunks;
    EpisodeSummary summary;
  };
  std::string run_id_;
  std::map<std::pair<std::uint32_t, std::string>, Partial> partial_;
};

}  // namespace eco::training
