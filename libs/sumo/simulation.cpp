#include "sumo/simulation.hpp"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string_view>

namespace eco::sumo {
namespace {
std::atomic<bool> g_instance{false};

bool on_path(std::string_view program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string_view rest = path;
  while (!rest.empty()) {
    const auto colon = rest.find(':');
    const std::filesystem::path dir(rest.substr(0, colon));
    std::error_code error;
    if (std::filesystem::is_regular_file(dir / program, error)) return true;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return false;
}

// libtraci starts sumo-gui through the shell and then waits for it to listen: a missing display or
// program would show up only as a minute of retries.
void check_gui_environment() {
  if (std::getenv("DISPLAY") == nullptr) {
    throw std::runtime_error(
        "--gui needs an X display: DISPLAY is not set (run under xvfb-run "
        "on a machine without one)");
  }
  if (!on_path("sumo-gui")) throw std::runtime_error("--gui needs sumo-gui, which is not on PATH");
}

// The shell gets the options joined by spaces: one with a space or a shell character in it would
// be split or run.
void check_gui_options(const std::vector<std::string>& options) {
  for (const auto& option : options) {
    if (option.find_first_of(" \t\n'\"\\$`;&|<>()*?[]#~") != std::string::npos) {
      throw std::runtime_error("--gui: sumo-gui is started through a shell, and '" + option +
                               "' has a space or a shell character in it");
    }
  }
}
}  // namespace

Simulation::Simulation(Backend backend) : backend_(backend) {
  if (backend == Backend::gui) check_gui_environment();
  if (g_instance.exchange(true)) {
    throw std::logic_error("SUMO allows one simulation per process; one exists already");
  }
  use_backend(backend);
}

Simulation::~Simulation() {
  if (loaded_) {
    try {
      api().simulation.close();
    } catch (...) {
      // Closing during shutdown: nothing left to report to.
    }
  }
  use_backend(Backend::in_process);
  g_instance = false;
}

void Simulation::load(const std::vector<std::string>& options) {
  if (!loaded_ && backend_ == Backend::gui) check_gui_options(options);
  try {
    if (loaded_) {
      api().simulation.load(options);
    } else {
      std::vector<std::string> command{"sumo"};
      if (backend_ == Backend::gui) {
        // Running at once and closing with the episode: the window is for watching.
        command = {"sumo-gui", "--start", "--quit-on-end"};
      }
      command.insert(command.end(), options.begin(), options.end());
      api().simulation.start(command);
    }
  } catch (const std::exception& e) {
    loaded_ = false;
    throw std::runtime_error(std::string("SUMO could not load the scenario: ") + e.what());
  }
  loaded_ = true;
}

}  // namespace eco::sumo
