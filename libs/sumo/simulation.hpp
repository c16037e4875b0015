#pragma once
// The process's one SUMO simulation. In process (libsumo) SUMO keeps global state, so there can be
// only one simulation per process, and episodes reuse it by reloading (about 10 ms) rather than
// restarting. With the GUI backend the same calls drive a sumo-gui window over TraCI (libtraci):
// the same simulation, shown, at the cost of a socket round trip per call.
#include <string>
#include <vector>

#include "sumo/sumo_api.hpp"

namespace eco::sumo {

class Simulation {
 public:
  explicit Simulation(Backend backend = Backend::in_process);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Starts (first call) or reloads SUMO with command-line options, e.g. {"-n", "x.net.xml"}.
  // Throws std::runtime_error with SUMO's message when the files do not load, and, for the GUI,
  // when there is no display or no sumo-gui to start.
  void load(const std::vector<std::string>& options);
  bool loaded() const { return loaded_; }
  Backend backend() const { return backend_; }

 private:
  Backend backend_;
  bool loaded_ = false;
};

}  // namespace eco::sumo
