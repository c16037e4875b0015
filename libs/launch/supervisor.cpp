#include "launch/supervisor.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "launch/environment.hpp"
#include "launch/health.hpp"
#include "launch/log_mux.hpp"
#include "launch/process.hpp"
#include "launch/restart_policy.hpp"

namespace eco::launch {
namespace {

constexpr std::size_t kCheckOutputLimit = 1024;

enum class State { waiting, running, backoff, done };

struct CheckRun {
  pid_t pid = -1;
  int run = 0;  // the run of the service it checks: a late result of an earlier run is dropped
  TimePoint deadline{};
  bool timed_out = false;
  std::string output;
};

struct Unit {
  const Service* spec = nullptr;
  std::vector<std::size_t> dependents;
  State state = State::waiting;
  pid_t pid = -1;  // also its process group
  TimePoint started_at{};
  TimePoint restart_at{};
  TimePoint kill_at{};
  bool term_sent = false;
  bool kill_sent = false;
  bool restart_when_stopped = false;  // stopped because it was unhealthy
  int restarts = 0;
  int quick_failures = 0;
  int run = 0;  // counts starts
  bool ever_started = false;
  bool exited_ok = false;  // exited with 0 at least once (service_completed_successfully)
  bool spawn_failed = false;
  std::string not_started;  // why it never ran, when it did not
  std::optional<ExitStatus> last_exit;
  std::optional<HealthTracker> health;
  CheckRun check;
};

struct Stream {
  int fd = -1;
  std::size_t unit = 0;
  bool check = false;  // a health check's output: kept for the message, not printed
  bool closed = false;
  LineSplitter splitter;
};

std::string signal_name(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  return abbrev ? std::string("SIG") + abbrev : std::to_string(signal);
}

// A multi-line shell command in one event line.
std::string escaped_newlines(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\n' ? std::string("\\n") : std::string(1, c);
  return out;
}

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

class Supervisor {
 public:
  Supervisor(const Plan& plan, const SupervisorOptions& options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  int run();

 private:
  void tick(TimePoint now);
  bool finished() const;
  TimePoint next_deadline(TimePoint now) const;
  int result() const;

  void start(std::size_t index, TimePoint now);
  void start_check(std::size_t index, TimePoint now);
  void check_result(Unit& u, bool passed, TimePoint now);
  void stop(Unit& u, TimePoint now, const std::string& why);
  void begin_shutdown(const std::string& why);

  void handle_signals(TimePoint now);
  void on_reaped(pid_t pid, int status, TimePoint now);
  void on_service_exit(std::size_t index, const ExitStatus& exit, TimePoint now);
  void on_check_exit(std::size_t index, const ExitStatus& exit, TimePoint now);

  void read_stream(Stream& s);
  void drain(std::size_t unit, bool check);
  void deliver(const Stream& s, std::string_view line);

  // true: satisfied; false: never will be (with the reason); nullopt: not yet.
  std::optional<bool> dependency_state(const Dependency& d, std::string& reason) const;
  Duration grace_for(const Unit& u) const;
  SpawnSpec spawn_spec(const Unit& u, std::vector<std::string> argv) const;
  const std::string& name(const Unit& u) const { return u.spec->name; }
  Unit& unit(const std::string& name) { return units_[index_.at(name)]; }
  const Unit& unit(const std::string& name) const { return units_[index_.at(name)]; }

  const Plan& plan_;
  SupervisorOptions options_;
  std::vector<Unit> units_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::unique_ptr<Stream>> streams_;
  std::vector<std::string> base_env_;
  std::unique_ptr<LogMux> log_;
  int signal_fd_ = -1;
  sigset_t old_mask_{};
  bool stopping_ = false;
  bool forced_ = false;
  int stop_signal_ = 0;  // the signal that asked for the end, if one did
};

Supervisor::Supervisor(const Plan& plan, const SupervisorOptions& options)
    : plan_(plan), options_(options), base_env_(current_environment()) {
  const auto& services = plan_.project.services;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < services.size(); ++i) {
    Unit u;
    u.spec = &services[i];
    units_.push_back(u);
    index_[services[i].name] = i;
    names.push_back(services[i].name);
  }
  for (std::size_t i = 0; i < services.size(); ++i) {
    for (const auto& d : services[i].depends_on)
      units_[index_.at(d.service)].dependents.push_back(i);
  }
  log_ = std::make_unique<LogMux>(names, options_.log_dir, options_.color, options_.out_fd,
                                  options_.event_fd);
}

Supervisor::~Supervisor() {
  // Only reached with children alive when something threw: leave nothing running behind.
  for (auto& u : units_) {
    if (u.pid > 0) signal_group(u.pid, SIGKILL);
    if (u.check.pid > 0) signal_group(u.check.pid, SIGKILL);
  }
  for (auto& s : streams_) {
    if (!s->closed) ::close(s->fd);
  }
  if (signal_fd_ >= 0) {
    ::close(signal_fd_);
    ::sigprocmask(SIG_SETMASK, &old_mask_, nullptr);
  }
}

int Supervisor::run() {
  // Block the signals before the first child exists, so that no SIGCHLD or Ctrl-C can be lost
  // between a spawn and the poll that would see it.
  sigset_t mask;
  sigemptyset(&mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&mask, s);
  ::sigprocmask(SIG_BLOCK, &mask, &old_mask_);
  signal_fd_ = ::signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
  if (signal_fd_ < 0) throw std::runtime_error(std::string("signalfd: ") + std::strerror(errno));
  ::signal(SIGPIPE, SIG_IGN);
  become_subreaper();

  for (const auto& d : plan_.project.dirs) {
    std::error_code ec;
    std::filesystem::create_directories(plan_.project.project_dir / d, ec);
    if (ec) log_->event("cannot create " + d + ": " + ec.message());
  }
  std::string order;
  for (const auto& u : units_) order += (order.empty() ? "" : ", ") + name(u);
  log_->event("starting " + order + " (logs in " + options_.log_dir.string() + ")");

  std::vector<pollfd> fds;
  std::vector<Stream*> polled;
  for (;;) {
    tick(Clock::now());
    if (finished()) break;
    fds.assign(1, pollfd{signal_fd_, POLLIN, 0});
    polled.clear();
    for (auto& s : streams_) {
      fds.push_back(pollfd{s->fd, POLLIN, 0});
      polled.push_back(s.get());
    }
    const TimePoint now = Clock::now();
    const auto wait = std::chrono::ceil<std::chrono::milliseconds>(next_deadline(now) - now);
    const int timeout = static_cast<int>(std::clamp<long long>(wait.count(), 0, 1000));
    if (::poll(fds.data(), fds.size(), timeout) < 0 && errno != EINTR) {
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    // Output first, then exits: a service's last lines come before the news of its end.
    for (std::size_t i = 0; i < polled.size(); ++i) {
      if (!polled[i]->closed && (fds[i + 1].revents & (POLLIN | POLLHUP | POLLERR))) {
        read_stream(*polled[i]);
      }
    }
    if (fds[0].revents & POLLIN) handle_signals(Clock::now());
    std::erase_if(streams_, [](const std::unique_ptr<Stream>& s) { return s->closed; });
  }
  return result();
}

void Supervisor::tick(TimePoint now) {
  if (!stopping_) {
    for (std::size_t i = 0; i < units_.size() && !stopping_; ++i) {
      Unit& u = units_[i];
      if (u.state == State::backoff && now >= u.restart_at) {
        start(i, now);
      } else if (u.state == State::waiting) {
        bool ready = true;
        std::string blocked;
        for (const auto& d : u.spec->depends_on) {
          std::string reason;
          const auto state = dependency_state(d, reason);
          if (!state) {
            ready = false;
          } else if (!*state && d.required) {
            blocked = reason;
            break;
          }
        }
        if (!blocked.empty()) {
          u.state = State::done;
          u.not_started = blocked;
          log_->event(name(u), "not started: " + blocked);
          if (options_.exit_with == name(u)) begin_shutdown(name(u) + " cannot start");
        } else if (ready) {
          start(i, now);
        }
      }
    }
  }
  for (std::size_t i = 0; i < units_.size(); ++i) {
    Unit& u = units_[i];
    if (!stopping_ && u.state == State::running && u.health && !u.term_sent && u.check.pid < 0 &&
        now >= u.health->next_check()) {
      start_check(i, now);
    }
    if (u.check.pid > 0 && !u.check.timed_out && now >= u.check.deadline) {
      signal_group(u.check.pid, SIGKILL);
      u.check.timed_out = true;
    }
    if (u.state == State::running && u.term_sent && !u.kill_sent && now >= u.kill_at) {
      signal_group(u.pid, SIGKILL);
      u.kill_sent = true;
      log_->event(name(u), "still running " + format_duration(grace_for(u)) +
                               " after SIGTERM: sending SIGKILL");
    }
  }
  if (stopping_) {
    // Reverse dependency order: a service is asked to stop once nothing that depends on it runs.
    for (auto it = units_.rbegin(); it != units_.rend(); ++it) {
      if (it->state != State::running || it->term_sent) continue;
      const bool dependents_run =
          std::any_of(it->dependents.begin(), it->dependents.end(),
                      [&](std::size_t d) { return units_[d].state == State::running; });
      if (!dependents_run) stop(*it, now, "");
    }
  } else if (std::all_of(units_.begin(), units_.end(),
                         [](const Unit& u) { return u.state == State::done; })) {
    stopping_ = true;
    log_->event("every service has ended");
  }
}

bool Supervisor::finished() const {
  if (!stopping_) return false;
  return std::none_of(units_.begin(), units_.end(),
                      [](const Unit& u) { return u.state == State::running || u.check.pid > 0; });
}

TimePoint Supervisor::next_deadline(TimePoint now) const {
  TimePoint next = now + std::chrono::seconds(1);
  for (const auto& u : units_) {
    if (u.state == State::backoff) next = std::min(next, u.restart_at);
    if (u.state == State::running && u.health && u.check.pid < 0 && !stopping_) {
      next = std::min(next, u.health->next_check());
    }
    if (u.check.pid > 0 && !u.check.timed_out) next = std::min(next, u.check.deadline);
    if (u.state == State::running && u.term_sent && !u.kill_sent) next = std::min(next, u.kill_at);
  }
  return next;
}

int Supervisor::result() const {
  if (options_.exit_with) {
    const Unit& u = unit(*options_.exit_with);
    if (u.spawn_failed) return 127;
    if (u.last_exit) return u.last_exit->shell_code();
    return stop_signal_ != 0 ? 128 + stop_signal_ : 1;
  }
  if (stop_signal_ != 0) return 0;
  const bool all_ok = std::all_of(units_.begin(), units_.end(), [](const Unit& u) {
    return u.ever_started && !u.spawn_failed && u.last_exit && u.last_exit->success();
  });
  return all_ok ? 0 : 1;
}

SpawnSpec Supervisor::spawn_spec(const Unit& u, std::vector<std::string> argv) const {
  SpawnSpec spec;
  spec.argv = std::move(argv);
  spec.env = service_environment(plan_.project, *u.spec, base_env_);
  spec.cwd = working_dir(plan_.project, *u.spec);
  return spec;
}

void Supervisor::start(std::size_t index, TimePoint now) {
  Unit& u = units_[index];
  const Command& c = u.spec->command;
  const auto argv = c.shell ? std::vector<std::string>{"/bin/sh", "-c", c.argv.front()} : c.argv;
  Child child;
  try {
    child = spawn_child(spawn_spec(u, argv));
  } catch (const SpawnError& e) {
    // A missing program or folder will not appear by retrying: this is final.
    u.state = State::done;
    u.spawn_failed = true;
    u.not_started = e.what();
    log_->event(name(u), std::string("cannot start: ") + e.what());
    if (options_.exit_with == name(u)) begin_shutdown(name(u) + " cannot start");
    return;
  }
  const bool again = u.ever_started;
  u.state = State::running;
  u.pid = child.pid;
  u.started_at = now;
  u.ever_started = true;
  ++u.run;
  u.term_sent = u.kill_sent = u.restart_when_stopped = false;
  u.health.reset();
  if (u.spec->healthcheck.enabled) u.health.emplace(u.spec->healthcheck, now);
  auto stream = std::make_unique<Stream>();
  stream->fd = child.output_fd;
  stream->unit = index;
  streams_.push_back(std::move(stream));
  log_->event(name(u), std::string(again ? "restarted" : "started") + " (pid " +
                           std::to_string(child.pid) + "): " + escaped_newlines(command_line(c)));
}

void Supervisor::start_check(std::size_t index, TimePoint now) {
  Unit& u = units_[index];
  const HealthCheck& h = u.spec->healthcheck;
  const auto argv = h.shell ? std::vector<std::string>{"/bin/sh", "-c", h.test.front()} : h.test;
  u.check.output.clear();
  u.check.timed_out = false;
  try {
    const Child child = spawn_child(spawn_spec(u, argv));
    u.check.pid = child.pid;
    u.check.run = u.run;
    u.check.deadline = now + h.timeout;
    auto stream = std::make_unique<Stream>();
    stream->fd = child.output_fd;
    stream->unit = index;
    stream->check = true;
    streams_.push_back(std::move(stream));
  } catch (const SpawnError& e) {
    u.check.output = e.what();
    check_result(u, false, now);
  }
}

void Supervisor::check_result(Unit& u, bool passed, TimePoint now) {
  if (!u.health || !u.health->record(passed, now)) return;
  if (u.health->status() == Health::healthy) {
    log_->event(name(u), "healthy");
    return;
  }
  const std::string output = one_line(u.check.output);
  log_->event(name(u), "unhealthy: " + std::to_string(u.health->failing_streak()) +
                           " failed checks in a row" + (output.empty() ? "" : "; last: " + output));
  if (u.state == State::running && !u.term_sent && !stopping_ &&
      restart_when_unhealthy(u.spec->restart, u.restarts)) {
    u.restart_when_stopped = true;
    stop(u, now, " to restart it (restart: " + restart_policy_name(u.spec->restart) + ")");
  }
}

void Supervisor::stop(Unit& u, TimePoint now, const std::string& why) {
  signal_group(u.pid, SIGTERM);
  u.term_sent = true;
  u.kill_at = now + grace_for(u);
  log_->event(name(u),
              "stopping" + why + ": SIGTERM, SIGKILL after " + format_duration(grace_for(u)));
}

void Supervisor::begin_shutdown(const std::string& why) {
  if (stopping_) return;
  stopping_ = true;
  log_->event("stopping every service: " + why);
  for (auto& u : units_) {
    if (u.state == State::waiting || u.state == State::backoff) {
      if (!u.ever_started) u.not_started = "stopped before it started";
      u.state = State::done;
    }
    if (u.check.pid > 0) {
      signal_group(u.check.pid, SIGKILL);
      u.check.timed_out = true;
    }
  }
}

void Supervisor::handle_signals(TimePoint now) {
  signalfd_siginfo info;
  bool children = false;
  while (::read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
    const int signo = static_cast<int>(info.ssi_signo);
    if (signo == SIGCHLD) {
      children = true;
    } else if (!stopping_) {
      stop_signal_ = signo;
      begin_shutdown("got " + signal_name(signo) + " (again to kill at once)");
    } else if (!forced_) {
      forced_ = true;
      log_->event("got " + signal_name(signo) + " again: killing every service now");
      for (auto& u : units_) {
        if (u.state == State::running) {
          signal_group(u.pid, SIGKILL);
          u.term_sent = u.kill_sent = true;
        }
      }
    }
  }
  if (!children) return;
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) on_reaped(pid, status, now);
}

void Supervisor::on_reaped(pid_t pid, int status, TimePoint now) {
  // Orphaned grandchildren come here too (the runner is a subreaper); they need no more.
  for (std::size_t i = 0; i < units_.size(); ++i) {
    if (units_[i].pid == pid) return on_service_exit(i, decode_wait_status(status), now);
    if (units_[i].check.pid == pid) return on_check_exit(i, decode_wait_status(status), now);
  }
}

void Supervisor::on_service_exit(std::size_t index, const ExitStatus& exit, TimePoint now) {
  Unit& u = units_[index];
  drain(index, false);
  // What the service left behind goes with it, as everything in a container goes with its end.
  signal_group(u.pid, SIGKILL);
  u.pid = -1;
  if (u.check.pid > 0) {
    signal_group(u.check.pid, SIGKILL);
    u.check.timed_out = true;
  }
  u.last_exit = exit;
  if (exit.success()) u.exited_ok = true;
  const bool unhealthy_restart = u.restart_when_stopped;
  const bool stopped = u.term_sent;
  u.term_sent = u.kill_sent = u.restart_when_stopped = false;
  u.health.reset();
  if (stopping_) {
    u.state = State::done;
    log_->event(name(u), (stopped ? "stopped: " : "") + exit.describe());
    return;
  }
  if (now - u.started_at >= kStableRun) u.quick_failures = 0;
  if (unhealthy_restart || restart_after_exit(u.spec->restart, exit, u.restarts)) {
    ++u.restarts;
    const Duration pause = restart_backoff(u.quick_failures++);
    u.state = State::backoff;
    u.restart_at = now + pause;
    const int limit =
        u.spec->restart.mode == RestartMode::on_failure ? u.spec->restart.max_retries : 0;
    log_->event(name(u), exit.describe() + "; restart " + std::to_string(u.restarts) +
                             (limit > 0 ? " of " + std::to_string(limit) : "") + " in " +
                             format_duration(pause));
    return;
  }
  u.state = State::done;
  const bool policy = u.spec->restart.mode != RestartMode::no;
  log_->event(name(u), exit.describe() + (policy ? "; not restarted (restart: " +
                                                       restart_policy_name(u.spec->restart) + ")"
                                                 : ""));
  if (options_.exit_with == name(u)) begin_shutdown(name(u) + " has ended");
}

void Supervisor::on_check_exit(std::size_t index, const ExitStatus& exit, TimePoint now) {
  Unit& u = units_[index];
  drain(index, true);
  signal_group(u.check.pid, SIGKILL);
  u.check.pid = -1;
  const bool timed_out = u.check.timed_out;
  if (timed_out) u.check.output = "timed out after " + format_duration(u.spec->healthcheck.timeout);
  if (u.state == State::running && !u.term_sent && !stopping_ && u.check.run == u.run) {
    if (!timed_out && !exit.success() && u.check.output.empty()) u.check.output = exit.describe();
    check_result(u, !timed_out && exit.success(), now);
  }
}

void Supervisor::deliver(const Stream& s, std::string_view line) {
  Unit& u = units_[s.unit];
  if (!s.check) {
    log_->line(name(u), line);
    return;
  }
  u.check.output += std::string(line) + "\n";
  if (u.check.output.size() > kCheckOutputLimit) {
    u.check.output.erase(0, u.check.output.size() - kCheckOutputLimit);
  }
}

void Supervisor::read_stream(Stream& s) {
  char buffer[16384];
  const auto on_line = [&](std::string_view line) { deliver(s, line); };
  for (;;) {
    const ssize_t n = ::read(s.fd, buffer, sizeof buffer);
    if (n > 0) {
      s.splitter.feed(std::string_view(buffer, static_cast<std::size_t>(n)), on_line);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    s.splitter.finish(on_line);  // end of the stream, or an error that ends it
    ::close(s.fd);
    s.closed = true;
    return;
  }
}

void Supervisor::drain(std::size_t unit, bool check) {
  for (auto& s : streams_) {
    if (!s->closed && s->unit == unit && s->check == check) read_stream(*s);
  }
}

std::optional<bool> Supervisor::dependency_state(const Dependency& d, std::string& reason) const {
  const Unit& dep = unit(d.service);
  const auto ended = [&]() {
    if (!dep.not_started.empty()) return "dependency " + d.service + " did not start";
    return "dependency " + d.service + " " +
           (dep.last_exit ? dep.last_exit->describe() : std::string("ended")) +
           " and is not restarted";
  };
  switch (d.condition) {
    case Condition::started:
      if (dep.ever_started) return true;
      break;
    case Condition::healthy:
      if (dep.state == State::running && dep.health && dep.health->status() == Health::healthy) {
        return true;
      }
      if (dep.state == State::running && dep.health && dep.health->status() == Health::unhealthy &&
          !restart_when_unhealthy(dep.spec->restart, dep.restarts)) {
        reason = "dependency " + d.service + " is unhealthy and is not restarted";
        return false;
      }
      break;
    case Condition::completed_successfully:
      if (dep.exited_ok) return true;
      break;
  }
  if (dep.state == State::done) {
    reason = ended();
    return false;
  }
  return std::nullopt;
}

Duration Supervisor::grace_for(const Unit& u) const {
  if (options_.grace) return *options_.grace;
  return u.spec->stop_grace_period.value_or(kDefaultGrace);
}

}  // namespace

int supervise(const Plan& plan, const SupervisorOptions& options) {
  Supervisor supervisor(plan, options);
  return supervisor.run();
}

}  // namespace eco::launch
