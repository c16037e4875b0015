// The GUI backend's checks, made before anything is started: no SUMO runs in these tests.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "sumo/simulation.hpp"

namespace {

// Sets an environment variable for one test and puts the old value back.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// A folder with an executable called sumo-gui that is never run.
std::filesystem::path fake_gui_folder() {
  const auto dir = std::filesystem::temp_directory_path() / "eco-sumo-simulation-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sumo-gui") << "#!/bin/sh\nexit 1\n";
  std::filesystem::permissions(dir / "sumo-gui", std::filesystem::perms::owner_all);
  return dir;
}

TEST(SumoSimulation, GuiWithoutADisplayIsRefusedBeforeAnythingStarts) {
  ScopedEnv display("DISPLAY", nullptr);
  const auto why = message_of([] { eco::sumo::Simulation s(eco::sumo::Backend::gui); });
  EXPECT_NE(why.find("needs an X display"), std::string::npos) << why;
}

TEST(SumoSimulation, GuiWithoutSumoGuiOnThePathIsRefused) {
  ScopedEnv display("DISPLAY", ":99");
  ScopedEnv path("PATH", std::filesystem::temp_directory_path().c_str());
  const auto why = message_of([] { eco::sumo::Simulation s(eco::sumo::Backend::gui); });
  EXPECT_NE(why.find("sumo-gui, which is not on PATH"), std::string::npos) << why;
}

TEST(SumoSimulation, GuiOptionsWithShellCharactersAreRefusedAndNothingIsLoaded) {
  ScopedEnv display("DISPLAY", ":99");
  ScopedEnv path("PATH", fake_gui_folder().c_str());
  eco::sumo::Simulation simulation(eco::sumo::Backend::gui);
  for (const std::string bad : {"my net.net.xml", "a;rm -rf x", "$(id)", "x`y`"}) {
    const auto why = message_of([&] { simulation.load({"--net-file", bad}); });
    EXPECT_NE(why.find("shell character"), std::string::npos) << bad << ": " << why;
    EXPECT_NE(why.find(bad), std::string::npos) << why;
    EXPECT_FALSE(simulation.loaded());
  }
}

TEST(SumoSimulation, OneSimulationPerProcess) {
  eco::sumo::Simulation first;
  EXPECT_THROW(eco::sumo::Simulation second, std::logic_error);
  EXPECT_EQ(first.backend(), eco::sumo::Backend::in_process);
}

}  // namespace
