#include "worker_node.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <thread>

#include "dds/topics.hpp"
#include "learn/policy_file.hpp"
#include "service/runtime.hpp"
#include "training/wire.hpp"

namespace eco::trainer_service {

WorkerNode::WorkerNode(const training::TrainingConfig& config, std::string worker_id)
    : config_(config),
      worker_id_(std::move(worker_id)),
      participant_([&] {
        auto o = config.dds;
        o.name = "eco-rollout-worker " + worker_id_;
        return o;
      }()),
      weights_(participant_, dds::topics::kPolicyWeights),
      tasks_(participant_, dds::topics::kRolloutTask),
      chunks_(participant_, dds::topics::kRolloutChunk),
      status_(participant_, dds::topics::kWorkerStatus),
      runner_(config.evaluation, config.reward, config.ppo.gamma) {}

void WorkerNode::absorb_weights() {
  for (const auto& w : weights_.take()) {
    if (w.run_id() != config_.run_id) continue;
    if (actor_ && w.version() <= actor_version_) continue;
    const std::string name =
        "policy version " + std::to_string(w.version()) + " of run " + w.run_id();
    try {
      const auto& bytes = w.policy_file();
      const learn::PolicyBundle bundle = learn::decode_policy(
          std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), name);
      actor_.emplace(rl::Actor::from_bundle(bundle, config_.evaluation.nominal));
      actor_version_ = w.version();
    } catch (const std::exception& e) {
      // Keep acting with the last good version; the trainer will not assign tasks for this one
      // to a worker that cannot read it, it will time out and go elsewhere.
      std::cerr << "eco-rollout-worker " << worker_id_ << ": refused " << name << ": " << e.what()
                << "\n";
    }
  }
}

void WorkerNode::announce(bool busy, std::uint32_t task_id) {
  eco_msgs::training::WorkerStatus s;
  s.worker_id(worker_id_);
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  s.host(host);
  s.pid(static_cast<std::uint32_t>(::getpid()));
  s.run_id(config_.run_id);
  s.task_id(task_id);
  s.busy(busy);
  s.tasks_done(tasks_done_);
  status_.write(s);
}

void WorkerNode::run_task(const training::TaskSpec& task) {
  announce(true, task.task_id);
  const auto start = std::chrono::steady_clock::now();
  auto next_beat = start;
  bool abandoned = false;
  training::RolloutOutcome outcome = runner_.run(task, *actor_, [&] {
    if (std::chrono::steady_clock::now() >= next_beat) {
      announce(true, task.task_id);
      next_beat = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    }
    abandoned = service::stop_requested();
    return !abandoned;
  });
  if (abandoned) return;  // stopping: an episode cut short is not a sample of the task
  training::TaskResult result;
  result.task_id = task.task_id;
  result.version = task.version;
  result.worker_id = worker_id_;
  result.batch = std::move(outcome.batch);
  const auto& m = outcome.episode.metrics;
  result.summary = {
      m.co2_g_per_veh,
      m.mean_speed_m_s,
      m.throughput_veh_h,
      static_cast<std::uint64_t>(outcome.episode.steps),
      static_cast<std::uint64_t>(outcome.decisions),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
  for (const auto& chunk : training::chunk_messages(
           config_.run_id, result, static_cast<std::size_t>(config_.workers.chunk_floats))) {
    chunks_.write(chunk);
  }
  ++tasks_done_;
}

void WorkerNode::run(const std::filesystem::path& health_file) {
  service::HealthFile health(health_file);
  auto next_announce = std::chrono::steady_clock::now();
  while (!service::stop_requested()) {
    absorb_weights();
    for (const auto& t : tasks_.take()) {
      if (t.run_id() != config_.run_id || t.worker_id() != worker_id_) continue;
      try {
        const training::TaskSpec task = training::task_from_message(t);
        // Newest assignment wins; one of an old version waits until replaced (never run with
        // other weights than its own).
        assigned_ = task;
      } catch (const training::WireError& e) {
        std::cerr << "eco-rollout-worker " << worker_id_ << ": refused task: " << e.what() << "\n";
      }
    }
    if (assigned_ && actor_ && actor_version_ == assigned_->version) {
      const training::TaskSpec task = *assigned_;
      assigned_.reset();
      try {
        run_task(task);
      } catch (const std::exception& e) {
        std::cerr << "eco-rollout-worker " << worker_id_ << ": task " << task.task_id << " ("
                  << task.scenario_id << ") failed: " << e.what() << "\n";
      }
      next_announce = std::chrono::steady_clock::now();
    }
    if (std::chrono::steady_clock::now() >= next_announce) {
      announce(false, 0);
      health.beat();
      next_announce = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    }
    tasks_.wait(std::chrono::milliseconds(50));
  }
}

}  // namespace eco::trainer_service
