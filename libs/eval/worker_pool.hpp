#pragma once
// Parallel evaluation in worker processes: libsumo allows one simulation per process, so eco-eval
// starts N copies of itself in worker mode and hands each one task at a time over a pipe.
//
// Protocol, one line each way per task: the parent writes "<scenario> <seed>", the worker answers
// "ok <scenario> <seed> <csv fields>" or "error <scenario> <seed> <message>". A worker that dies
// fails its task with a message and is replaced; the other tasks go on.
#include <functional>
#include <string>
#include <vector>

namespace eco::eval {

struct Task {
  std::size_t scenario = 0;  // index into the selected scenarios
  int seed = 0;
};

struct TaskOutcome {
  Task task;
  bool ok = false;
  std::string payload;  // the CSV fields when ok, else the error message
};

class WorkerPool {
 public:
  // `worker_command`: argv of one worker process (its first element an executable path).
  WorkerPool(std::vector<std::string> worker_command, int workers);
  // Runs every task; `on_done` is called in the parent for each outcome as it arrives.
  void run(const std::vector<Task>& tasks, const std::function<void(const TaskOutcome&)>& on_done);

 private:
  std::vector<std::string> command_;
  int workers_;
};

// The worker side: reads task lines from stdin until EOF and answers on the original stdout;
// anything else the process prints to stdout (SUMO's messages) is sent to stderr instead.
// `evaluate` returns the CSV fields of a task or throws.
int serve_worker(const std::function<std::string(const Task&)>& evaluate);

}  // namespace eco::eval
