#include "eval/worker_pool.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace eco::eval {
namespace {

struct Worker {
  pid_t pid = -1;
  int to_worker = -1;
  int from_worker = -1;
  std::string buffer;
  std::optional<Task> in_flight;
};

Worker spawn_worker(const std::vector<std::string>& command) {
  int in_pipe[2];
  int out_pipe[2];
  if (::pipe(in_pipe) != 0 || ::pipe(out_pipe) != 0) {
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  for (int fd : {in_pipe[0], in_pipe[1], out_pipe[0], out_pipe[1]}) {
    posix_spawn_file_actions_addclose(&actions, fd);
  }
  std::vector<char*> argv;
  for (const auto& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Worker w;
  const int rc = ::posix_spawn(&w.pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  if (rc != 0) {
    ::close(in_pipe[1]);
    ::close(out_pipe[0]);
    throw std::runtime_error("cannot start worker " + command[0] + ": " + std::strerror(rc));
  }
  w.to_worker = in_pipe[1];
  w.from_worker = out_pipe[0];
  return w;
}

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

std::string exit_description(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return "unknown exit";
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "exit status " + std::to_string(WEXITSTATUS(status));
}

void close_worker(Worker& w) {
  if (w.to_worker >= 0) ::close(w.to_worker);
  if (w.from_worker >= 0) ::close(w.from_worker);
  w.to_worker = w.from_worker = -1;
}

TaskOutcome parse_answer(const std::string& line) {
  TaskOutcome out;
  std::istringstream in(line);
  std::string status;
  in >> status >> out.task.scenario >> out.task.seed;
  in.get();  // the separating space
  std::getline(in, out.payload);
  if (!in.eof() && in.fail()) throw std::runtime_error("malformed worker answer: " + line);
  out.ok = status == "ok";
  if (status != "ok" && status != "error") {
    throw std::runtime_error("malformed worker answer: " + line);
  }
  return out;
}

}  // namespace

WorkerPool::WorkerPool(std::vector<std::string> worker_command, int workers)
    : command_(std::move(worker_command)), workers_(std::max(1, workers)) {}

void WorkerPool::run(const std::vector<Task>& tasks,
                     const std::function<void(const TaskOutcome&)>& on_done) {
  // A worker that dies mid-write must not kill the parent with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  std::deque<Task> pending(tasks.begin(), tasks.end());
  std::vector<Worker> pool;
  const auto give_work = [&](Worker& w) {
    if (pending.empty()) {
      // End of input tells the worker to finish; its answer pipe closes when it has exited.
      ::close(w.to_worker);
      w.to_worker = -1;
      return;
    }
    w.in_flight = pending.front();
    pending.pop_front();
    // A failed write means the worker is gone: the end of file on its answer pipe reports it.
    write_all(w.to_worker, std::to_string(w.in_flight->scenario) + " " +
                               std::to_string(w.in_flight->seed) + "\n");
  };
  const int count = std::min<int>(workers_, static_cast<int>(tasks.size()));
  for (int i = 0; i < count; ++i) {
    pool.push_back(spawn_worker(command_));
    give_work(pool.back());
  }
  std::size_t finished = 0;
  while (finished < tasks.size()) {
    std::vector<pollfd> fds;
    std::vector<std::size_t> owners;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      if (pool[i].from_worker >= 0) {
        fds.push_back({pool[i].from_worker, POLLIN, 0});
        owners.push_back(i);
      }
    }
    if (fds.empty()) break;
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    }
    for (std::size_t k = 0; k < fds.size(); ++k) {
      if (fds[k].revents == 0) continue;
      Worker& w = pool[owners[k]];
      char chunk[65536];
      const ssize_t n = ::read(w.from_worker, chunk, sizeof chunk);
      if (n > 0) {
        w.buffer.append(chunk, static_cast<std::size_t>(n));
        for (auto eol = w.buffer.find('\n'); eol != std::string::npos; eol = w.buffer.find('\n')) {
          const TaskOutcome outcome = parse_answer(w.buffer.substr(0, eol));
          w.buffer.erase(0, eol + 1);
          w.in_flight.reset();
          ++finished;
          on_done(outcome);
          give_work(w);
        }
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      // End of file: the worker finished or died.
      close_worker(w);
      const std::string how = exit_description(w.pid);
      if (w.in_flight) {
        on_done({*w.in_flight, false, "worker process died (" + how + ")"});
        ++finished;
        w.in_flight.reset();
        if (!pending.empty()) {
          w = spawn_worker(command_);
          give_work(w);
        }
      }
    }
  }
  for (auto& w : pool) {
    if (w.from_worker >= 0) {
      close_worker(w);
      exit_description(w.pid);
    }
  }
}

int serve_worker(const std::function<std::string(const Task&)>& evaluate) {
  const int protocol = ::dup(STDOUT_FILENO);
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  std::string line;
  while (std::getline(std::cin, line)) {
    Task task;
    std::istringstream in(line);
    if (!(in >> task.scenario >> task.seed)) {
      std::cerr << "worker: malformed task line '" << line << "'\n";
      return 2;
    }
    std::string answer;
    try {
      answer = "ok " + std::to_string(task.scenario) + " " + std::to_string(task.seed) + " " +
               evaluate(task);
    } catch (const std::exception& e) {
      std::string message = e.what();
      for (char& c : message) {
        if (c == '\n' || c == '\r') c = ' ';
      }
      answer = "error " + std::to_string(task.scenario) + " " + std::to_string(task.seed) + " " +
               message;
    }
    if (!write_all(protocol, answer + "\n")) return 1;
  }
  return 0;
}

}  // namespace eco::eval
