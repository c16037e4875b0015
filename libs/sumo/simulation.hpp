#pragma once
// The process's one SUMO simulation through libsumo. libsumo runs SUMO inside this process and
// keeps global state, so there can be only one simulation per process, and episodes reuse it by
// reloading (about 10 ms) rather than restarting.
#include <string>
#include <vector>

namespace eco::sumo {

class Simulation {
 public:
  Simulation();
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Starts (first call) or reloads SUMO with command-line options, e.g. {"-n", "x.net.xml"}.
  // Throws std::runtime_error with SUMO's message when the files do not load.
  void load(const std::vector<std::string>& options);
  bool loaded() const { return loaded_; }

 private:
  bool loaded_ = false;
};

}  // namespace eco::sumo
