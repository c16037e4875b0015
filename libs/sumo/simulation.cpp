#include "sumo/simulation.hpp"

#include <libsumo/libsumo.h>

#include <atomic>
#include <stdexcept>

namespace eco::sumo {
namespace {
std::atomic<bool> g_instance{false};
}

Simulation::Simulation() {
  if (g_instance.exchange(true)) {
    throw std::logic_error("libsumo allows one simulation per process; one exists already");
  }
}

Simulation::~Simulation() {
  if (loaded_) {
    try {
      libsumo::Simulation::close();
    } catch (...) {
      // Closing during shutdown: nothing left to report to.
    }
  }
  g_instance = false;
}

void Simulation::load(const std::vector<std::string>& options) {
  try {
    if (loaded_) {
      libsumo::Simulation::load(options);
    } else {
      std::vector<std::string> command{"sumo"};
      command.insert(command.end(), options.begin(), options.end());
      libsumo::Simulation::start(command);
    }
  } catch (const std::exception& e) {
    loaded_ = false;
    throw std::runtime_error(std::string("SUMO could not load the scenario: ") + e.what());
  }
  loaded_ = true;
}

}  // namespace eco::sumo
