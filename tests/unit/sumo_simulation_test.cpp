// The GUI backend's checks, made before anything is started: no SUMO runs in these tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "sumo/simulation.hpp"
#include "test_support.hpp"

namespace {

using eco::test::error_of;
using eco::test::ScopedEnvironment;

// A folder with an executable called sumo-gui that is never run.
std::filesystem::path fake_gui_folder() {
  const auto dir = std::filesystem::temp_directory_path() / "eco-sumo-simulation-test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "sumo-gui") << "#!/bin/sh\nexit 1\n";
  std::filesystem::permissions(dir / "sumo-gui", std::filesystem::perms::owner_all);
  return dir;
}

TEST(SumoSimulation, GuiWithoutADisplayIsRefusedBeforeAnythingStarts) {
  ScopedEnvironment display("DISPLAY", nullptr);
  const auto why =
      error_of<std::runtime_error>([] { eco::sumo::Simulation s(eco::sumo::Backend::gui); });
  EXPECT_NE(why.find("needs an X display"), std::string::npos) << why;
}

TEST(SumoSimulation, GuiWithoutSumoGuiOnThePathIsRefused) {
  ScopedEnvironment display("DISPLAY", ":99");
  ScopedEnvironment path("PATH", std::filesystem::temp_directory_path().c_str());
  const auto why =
      error_of<std::runtime_error>([] { eco::sumo::Simulation s(eco::sumo::Backend::gui); });
  EXPECT_NE(why.find("sumo-gui, which is not on PATH"), std::string::npos) << why;
}

TEST(SumoSimulation, GuiOptionsWithShellCharactersAreRefusedAndNothingIsLoaded) {
  ScopedEnvironment display("DISPLAY", ":99");
  ScopedEnvironment path("PATH", fake_gui_folder().c_str());
  eco::sumo::Simulation simulation(eco::sumo::Backend::gui);
  for (const std::string bad : {"my net.net.xml", "a;rm -rf x", "$(id)", "x`y`"}) {
    const auto why = error_of<std::runtime_error>([&] { simulation.load({"--net-file", bad}); });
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
