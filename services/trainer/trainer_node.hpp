#pragma once
// The trainer: publishes each policy version, hands the iteration's tasks to the live rollout
// workers one at a time, gathers their transitions, and updates. A worker that falls silent or
// dies has its task handed to another and its partial chunks dropped; local workers that exit
// are started again. Checkpoints every N iterations; a resumed run continues from the newest.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "idl/trainingPubSubTypes.h"
#include "launch/process.hpp"
#include "training/learner.hpp"
#include "training/task_plan.hpp"
#include "training/training_config.hpp"
#include "training/wire.hpp"

namespace eco::trainer_service {

struct TrainerOptions {
  std::filesystem::path catalog;
  std::filesystem::path out_dir;
  bool resume = false;
  int local_workers = 0;
  std::filesystem::path worker_executable;  // eco-rollout-worker, for local workers
  std::filesystem::path config_file;
  int stop_after = -1;  // iterations to run in this process (-1: to the end), for tests
};

class TrainerNode {
 public:
  TrainerNode(training::TrainingConfig config, TrainerOptions options);
  ~TrainerNode();
  // Returns the process exit status: 0 when training completed, 1 if stopped by a signal.
  int run(const std::filesystem::path& health_file);

 private:
  struct Worker {
    std::chrono::steady_clock::time_point last_seen;
    std::optional<std::uint32_t> task;  // assigned, result not in yet
  };
  struct LocalWorker {
    std::string id;
    launch::Child child;
    std::string pending_output;
  };

  void start_local_worker(std::size_t index);
  void supervise_local_workers();
  void publish_policy();
  void absorb_status(std::chrono::steady_clock::time_point now);
  // Runs one iteration's tasks to completion; false if stopped first.
  bool roll_out(std::vector<training::TaskResult>& results);
  void checkpoint();

  training::TrainingConfig config_;
  TrainerOptions options_;
  training::Learner learner_;
  training::TaskPlan plan_;
  dds::Participant participant_;
  dds::Writer<eco_msgs::training::PolicyWeights, eco_msgs::training::PolicyWeightsPubSubType>
      weights_;
  dds::Writer<eco_msgs::training::RolloutTask, eco_msgs::training::RolloutTaskPubSubType> tasks_;
  dds::Reader<eco_msgs::training::RolloutChunk, eco_msgs::training::RolloutChunkPubSubType> chunks_;
  dds::Reader<eco_msgs::training::WorkerStatus, eco_msgs::training::WorkerStatusPubSubType> status_;
  std::map<std::string, Worker> workers_;
  std::vector<LocalWorker> local_;
  long faults_ = 0;
};

}  // namespace eco::trainer_service
