#include "trainer_node.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <deque>
#include <iostream>
#include <set>

#include "common/files.hpp"
#include "dds/topics.hpp"
#include "scenario/catalog.hpp"
#include "service/runtime.hpp"
#include "training_log.hpp"

extern char** environ;

namespace eco::trainer_service {
namespace {

using Clock = std::chrono::steady_clock;

std::string iteration_name(std::uint32_t version) {
  char name[32];
  std::snprintf(name, sizeof name, "iter-%06u", version);
  return name;
}

std::filesystem::path checkpoint_dir(const std::filesystem::path& out, std::uint32_t version) {
  return out / "checkpoints" / iteration_name(version);
}

std::filesystem::path snapshot_file(const std::filesystem::path& out, std::uint32_t version) {
  return out / "snapshots" / (iteration_name(version) + ".eco");
}

std::filesystem::path latest_checkpoint_file(const std::filesystem::path& out) {
  return out / "checkpoints" / "latest";
}

// A run that resumes takes its networks from its checkpoint, so the policy it first started from
// is not read again (and need not exist any more).
training::TrainingConfig starting_config(training::TrainingConfig config,
                                         const TrainerOptions& options) {
  if (options.resume && std::filesystem::exists(latest_checkpoint_file(options.out_dir))) {
    config.initial_policy.clear();
  }
  return config;
}

std::vector<std::string> environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  return env;
}

}  // namespace

TrainerNode::TrainerNode(training::TrainingConfig config, TrainerOptions options)
    : config_(std::move(config)),
      options_(std::move(options)),
      learner_(starting_config(config_, options_)),
      plan_(scenario::read_catalog(options_.catalog), config_.penetration, config_.seed,
            config_.episodes_per_iteration),
      participant_([&] {
        auto o = config_.dds;
        o.name = "eco-trainer " + config_.run_id;
        return o;
      }()),
      weights_(participant_, dds::topics::kPolicyWeights),
      tasks_(participant_, dds::topics::kRolloutTask),
      chunks_(participant_, dds::topics::kRolloutChunk),
      status_(participant_, dds::topics::kWorkerStatus) {
  std::filesystem::create_directories(options_.out_dir);
  const auto latest = latest_checkpoint_file(options_.out_dir);
  if (options_.resume && std::filesystem::exists(latest)) {
    const auto dir = options_.out_dir / "checkpoints" / read_text_file(latest);
    learner_.load_checkpoint(dir);
    std::cout << "eco-trainer: resumed " << config_.run_id << " from " << dir.string()
              << " (version " << learner_.version() << ")" << std::endl;
    return;
  }
  if (options_.resume) {
    std::cout << "eco-trainer: no checkpoint under " << options_.out_dir.string()
              << ", starting afresh" << std::endl;
  }
  if (!config_.initial_policy.empty()) {
    std::cout << "eco-trainer: starting from " << config_.initial_policy.string() << std::endl;
  }
}

TrainerNode::~TrainerNode() {
  for (auto& w : local_) {
    if (w.child.pid > 0) launch::signal_group(w.child.pid, SIGTERM);
  }
  for (auto& w : local_) {
    if (w.child.pid > 0) ::waitpid(w.child.pid, nullptr, 0);
    if (w.child.output_fd >= 0) ::close(w.child.output_fd);
  }
}

void TrainerNode::start_local_worker(std::size_t index) {
  LocalWorker& w = local_[index];
  launch::SpawnSpec spec;
  spec.argv = {options_.worker_executable.string(),
               "--config",
               options_.config_file.string(),
               "--worker-id",
               w.id,
               "--exit-with-parent"};
  spec.env = environment();
  spec.cwd = std::filesystem::current_path();
  w.child = launch::spawn_child(spec);
  std::cout << "eco-trainer: started local worker " << w.id << " (pid " << w.child.pid << ")"
            << std::endl;
}

void TrainerNode::supervise_local_workers() {
  for (std::size_t i = 0; i < local_.size(); ++i) {
    LocalWorker& w = local_[i];
    // Relay its output line by line, prefixed.
    char buf[4096];
    ssize_t n;
    while ((n = ::read(w.child.output_fd, buf, sizeof buf)) > 0) {
      w.pending_output.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = w.pending_output.find('\n')) != std::string::npos) {
        std::cerr << "[" << w.id << "] " << w.pending_output.substr(0, nl) << "\n";
        w.pending_output.erase(0, nl + 1);
      }
    }
    int status = 0;
    if (::waitpid(w.child.pid, &status, WNOHANG) == w.child.pid) {
      ++faults_;
      std::cerr << "eco-trainer: local worker " << w.id << " exited ("
                << (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                        : "status " + std::to_string(WEXITSTATUS(status)))
                << "); starting a replacement" << std::endl;
      ::close(w.child.output_fd);
      start_local_worker(i);
    }
  }
}

void TrainerNode::publish_policy() {
  const std::string bytes = learn::encode_policy(learner_.policy());
  eco_msgs::training::PolicyWeights w;
  w.run_id(config_.run_id);
  w.version(learner_.version());
  w.policy_file(std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
  weights_.write(w);
}

void TrainerNode::absorb_status(Clock::time_point now) {
  for (const auto& s : status_.take()) {
    if (s.run_id() != config_.run_id || s.worker_id().empty()) continue;
    auto [it, fresh] = workers_.try_emplace(s.worker_id());
    if (fresh) {
      std::cout << "eco-trainer: worker " << s.worker_id() << " joined (" << s.host() << ", pid "
                << s.pid() << ")" << std::endl;
    }
    it->second.last_seen = now;
  }
}

bool TrainerNode::roll_out(std::vector<training::TaskResult>& results) {
  const std::uint32_t version = learner_.version();
  const std::vector<training::TaskSpec> tasks = plan_.iteration(version);
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < tasks.size(); ++i) pending.push_back(i);
  std::map<std::uint32_t, std::size_t> slot_of;
  for (std::size_t i = 0; i < tasks.size(); ++i) slot_of[tasks[i].task_id] = i;
  std::vector<std::optional<training::TaskResult>> done(tasks.size());
  std::size_t remaining = tasks.size();
  training::ChunkAssembler assembler(config_.run_id);
  const auto timeout = std::chrono::duration<double>(config_.workers.timeout_s);
  auto last_progress = Clock::now();

  while (remaining > 0) {
    if (service::stop_requested()) return false;
    const auto now = Clock::now();
    supervise_local_workers();
    absorb_status(now);
    // Workers silent too long are presumed dead: their task goes back to the queue.
    for (auto it = workers_.begin(); it != workers_.end();) {
      if (now - it->second.last_seen <= timeout) {
        ++it;
        continue;
      }
      ++faults_;
      std::cerr << "eco-trainer: worker " << it->first << " silent for "
                << config_.workers.timeout_s << " s, presumed dead";
      if (it->second.task) {
        const std::size_t slot = slot_of.at(*it->second.task);
        if (!done[slot]) pending.push_front(slot);
        assembler.drop(*it->second.task, it->first);
        std::cerr << "; task " << *it->second.task << " reassigned";
      }
      std::cerr << std::endl;
      it = workers_.erase(it);
    }
    // Idle workers get the next task.
    for (auto& [id, w] : workers_) {
      if (w.task || pending.empty()) continue;
      const std::size_t slot = pending.front();
      pending.pop_front();
      w.task = tasks[slot].task_id;
      tasks_.write(training::task_message(config_.run_id, id, tasks[slot]));
    }
    for (const auto& c : chunks_.take()) {
      try {
        auto r = assembler.add(c, version);
        if (!r) continue;
        const auto slot = slot_of.find(r->task_id);
        if (slot == slot_of.end())
          throw training::WireError("task " + std::to_string(r->task_id) +
                                    " is not of this iteration");
        auto w = workers_.find(r->worker_id);
        if (w != workers_.end() && w->second.task == r->task_id) w->second.task.reset();
        if (done[slot->second]) continue;  // a reassigned task finished twice: first one wins
        std::erase(pending, slot->second);
        done[slot->second] = std::move(*r);
        --remaining;
        last_progress = Clock::now();
      } catch (const training::WireError& e) {
        // Late chunks of an earlier version are expected after a reassignment; say so once each.
        std::cerr << "eco-trainer: dropped " << e.what() << std::endl;
      }
    }
    if (workers_.empty() && Clock::now() - last_progress > std::chrono::seconds(30)) {
      std::cerr << "eco-trainer: waiting for rollout workers to join (run " << config_.run_id << ")"
                << std::endl;
      last_progress = Clock::now();
    }
    chunks_.wait(std::chrono::milliseconds(20));
  }
  results.clear();
  for (auto& r : done) results.push_back(std::move(*r));
  return true;
}

void TrainerNode::checkpoint() {
  const auto dir = checkpoint_dir(options_.out_dir, learner_.version());
  learner_.save_checkpoint(dir);
  write_file_atomically(options_.out_dir / "checkpoints" / "latest", dir.filename().string());
  // Keep the newest two: the one being written can never be the only one.
  std::set<std::filesystem::path> all;
  for (const auto& e : std::filesystem::directory_iterator(options_.out_dir / "checkpoints")) {
    if (e.is_directory() && e.path().filename().string().rfind("iter-", 0) == 0) {
      all.insert(e.path());
    }
  }
  while (all.size() > 2) {
    std::filesystem::remove_all(*all.begin());
    all.erase(all.begin());
  }
}

int TrainerNode::run(const std::filesystem::path& health_file) {
  service::HealthFile health(health_file);
  for (int i = 0; i < options_.local_workers; ++i) {
    local_.push_back({config_.run_id + "-local-" + std::to_string(i), {}, {}});
    start_local_worker(local_.size() - 1);
  }
  TrainingLog log(options_.out_dir / "training_log.csv", learner_.version(), config_.iterations);
  std::cout << "eco-trainer: run " << config_.run_id << ", " << rl::to_string(config_.kind) << ", "
            << plan_.scenario_count() << " training scenarios, " << config_.episodes_per_iteration
            << " episodes per iteration, version " << learner_.version() << " of "
            << config_.iterations << std::endl;
  const auto start = Clock::now();
  int iterations_run = 0;
  while (static_cast<int>(learner_.version()) < config_.iterations) {
    if (options_.stop_after >= 0 && iterations_run >= options_.stop_after) break;
    publish_policy();
    health.beat("version " + std::to_string(learner_.version()));
    const auto rollout_start = Clock::now();
    std::vector<training::TaskResult> results;
    if (!roll_out(results)) {
      std::cout << "eco-trainer: stopped at version " << learner_.version()
                << "; resume with --resume" << std::endl;
      return 1;
    }
    const double rollout_s = std::chrono::duration<double>(Clock::now() - rollout_start).count();
    const training::IterationReport report = learner_.update(results, rollout_s);
    ++iterations_run;
    log.record(report, std::chrono::duration<double>(Clock::now() - start).count(), iterations_run);
    if (static_cast<int>(learner_.version()) % config_.checkpoint_every == 0 ||
        static_cast<int>(learner_.version()) == config_.iterations) {
      checkpoint();
    }
    if (config_.snapshot_every > 0 &&
        static_cast<int>(learner_.version()) % config_.snapshot_every == 0) {
      const auto file = snapshot_file(options_.out_dir, learner_.version());
      std::filesystem::create_directories(file.parent_path());
      learn::save_policy_file(file, learner_.policy());
    }
  }
  publish_policy();
  learn::save_policy_file(options_.out_dir / "policy.eco", learner_.policy());
  std::cout << "eco-trainer: version " << learner_.version() << " written to "
            << (options_.out_dir / "policy.eco").string() << "; " << faults_
            << " worker faults survived" << std::endl;
  return 0;
}

}  // namespace eco::trainer_service
