#pragma once
// A rollout worker: announces itself every half second, keeps the newest valid policy of its
// run, runs the task the trainer assigned to it with exactly that policy version, and streams the
// transitions back. It holds no training state, so killing it loses at most one episode.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "dds/participant.hpp"
#include "idl/trainingPubSubTypes.h"
#include "rl/actor.hpp"
#include "training/rollout_runner.hpp"
#include "training/training_config.hpp"

namespace eco::trainer_service {

class WorkerNode {
 public:
  WorkerNode(const training::TrainingConfig& config, std::string worker_id);
  // Until a stop signal.
  void run(const std::filesystem::path& health_file);

 private:
  void absorb_weights();
  void announce(bool busy, std::uint32_t task_id);
  void run_task(const training::TaskSpec& task);

  training::TrainingConfig config_;
  std::string worker_id_;
  dds::Participant participant_;
  dds::Reader<eco_msgs::training::PolicyWeights, eco_msgs::training::PolicyWeightsPubSubType>
      weights_;
  dds::Reader<eco_msgs::training::RolloutTask, eco_msgs::training::RolloutTaskPubSubType> tasks_;
  dds::Writer<eco_msgs::training::RolloutChunk, eco_msgs::training::RolloutChunkPubSubType> chunks_;
  dds::Writer<eco_msgs::training::WorkerStatus, eco_msgs::training::WorkerStatusPubSubType> status_;
  training::RolloutRunner runner_;
  std::optional<rl::Actor> actor_;
  std::uint32_t actor_version_ = 0;
  std::optional<training::TaskSpec> assigned_;
  std::uint64_t tasks_done_ = 0;
};

}  // namespace eco::trainer_service
