// The dashboard's pure parts: the IDM baseline file, the JSON views and the Prometheus text.
// Its HTTP side is tested against the real monitor (tests/integration/emission_monitor_test) and
// in a browser (tests/browser).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dashboard/idm_baseline.hpp"
#include "dashboard/json_view.hpp"
#include "dashboard/prometheus.hpp"
#include "dashboard/web_assets.hpp"

namespace eco::dashboard {
namespace {

namespace fs = std::filesystem;
namespace fm = fleet_monitor;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("eco_dashboard_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

std::string error_of(const fs::path& file) {
  try {
    IdmBaselines::load(file);
  } catch (const BaselineError& e) {
    return e.what();
  }
  return "no error";
}

TEST(IdmBaselines, IdmRowsBySeedsAveragedAndClearErrors) {
  const std::string header =
      "scenario_id,method,seed,co2_g_per_veh,mean_speed_m_s,throughput_veh_h\n";
  const auto b = IdmBaselines::load(write(
      "ok.csv", header + "a-p20,idm,0,100,8,900\na-p20,idm,1,120,10,1100\na-p20,nominal,0,1,1,1\n"
                         "b-p20,idm,0,50,12,700\n"));
  EXPECT_EQ(b.size(), 2u);
  const auto a = b.find("a-p20");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->seeds, 2);
  EXPECT_DOUBLE_EQ(a->co2_g_per_veh, 110.0);
  EXPECT_DOUBLE_EQ(a->mean_speed_m_s, 9.0);
  EXPECT_DOUBLE_EQ(a->throughput_veh_h, 1000.0);
  EXPECT_FALSE(b.find("c-p20"));

  const std::string missing = error_of(write("missing.csv", "scenario_id,method\na,idm\n"));
  EXPECT_NE(missing.find("co2_g_per_veh"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing.csv"), std::string::npos) << missing;
  const std::string bad = error_of(write("bad.csv", header + "a,idm,0,lots,8,900\n"));
  EXPECT_NE(bad.find("bad.csv"), std::string::npos) << bad;
  const std::string none = error_of(write("none.csv", header + "a,nominal,0,1,1,1\n"));
  EXPECT_NE(none.find("no row with method 'idm'"), std::string::npos) << none;
  EXPECT_NE(error_of("/no/such/file.csv").find("cannot be read"), std::string::npos);
}

fm::FramePtr sample_frame() {
  fm::LiveFrame f;
  f.sequence = 7;
  f.snapshot.episode_id = "ep-1";
  f.snapshot.scenario_id = "a-p20";
  f.snapshot.episode_open = true;
  f.snapshot.tick = 40;
  f.snapshot.time_s = 45.0;
  f.snapshot.totals = fm::FleetTotals().totals();
  f.snapshot.totals[fm::fleet_group()] = {30.0, 0.0, 2.0, 0.0, 4, 1, 8.0};
  f.snapshot.totals[fm::class_group(fm::VehicleKind::av)] = {10.0, 0.0, 0.5, 0.0, 1, 0, 9.0};
  f.snapshot.totals[fm::approach_group("W_in")] = {20.0, 0.0, 1.0, 0.0, 3, 1, 7.0};
  f.snapshot.totals[fm::approach_group(":C")] = {10.0, 0.0, 1.0, 0.0, 1, 0, 9.0};
  f.point = fm::series_point(f.snapshot, {}, {"ep-1", 40, 60, 2, 0});
  f.services = {{"monitor", "", true, 0, 0.0, 0}, {"sim \"1\"", "eco/sim/clock", false, 0, {}, 0}};
  f.lockstep.counts = {"ep-1", 40, 60, 2, 0};
  f.lockstep.policy = "nominal";
  f.lockstep.policy_version = 2;
  return std::make_shared<const fm::LiveFrame>(std::move(f));
}

TEST(JsonView, FrameWithClassesApproachesHealthAndBaseline) {
  EXPECT_EQ(frame_json(nullptr, {}).dump(), R"({"episode":null,"sequence":0})");
  const auto baselines = IdmBaselines::load(write(
      "b.csv",
      "scenario_id,method,co2_g_per_veh,mean_speed_m_s,throughput_veh_h\na-p20,idm,99,8,900\n"));
  const auto j = frame_json(sample_frame(), baselines);
  EXPECT_EQ(j["sequence"], 7);
  EXPECT_EQ(j["episode"]["episode_id"], "ep-1");
  EXPECT_DOUBLE_EQ(j["totals"]["av"]["co2_g"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["av_share"].get<double>(), 0.25);
  ASSERT_EQ(j["approaches"].size(), 2u);
  EXPECT_EQ(j["approaches"][0]["name"], ":C");
  EXPECT_EQ(j["approaches"][0]["kind"], "intersection");
  EXPECT_EQ(j["approaches"][1]["kind"], "approach");
  EXPECT_EQ(j["point"]["commands_applied"], 60);
  EXPECT_EQ(j["lockstep"]["policy"], "nominal");
  EXPECT_EQ(j["lockstep"]["policy_version"], 2);
  EXPECT_TRUE(j["services"][1]["last_seen_s"].is_null());
  EXPECT_DOUBLE_EQ(j["idm_baseline"]["co2_g_per_veh"].get<double>(), 99.0);
  EXPECT_TRUE(frame_json(sample_frame(), {})["idm_baseline"].is_null());
}

TEST(Prometheus, TextFormatWithEscapedLabels) {
  EXPECT_EQ(escape_label("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
  const std::string empty = metrics_text(nullptr, {0, 0});
  EXPECT_NE(empty.find("eco_monitor_reports_total 0\n"), std::string::npos) << empty;
  EXPECT_EQ(empty.find("eco_fleet_co2_grams"), std::string::npos);

  const std::string m = metrics_text(sample_frame(), {2, 1});
  EXPECT_NE(m.find("# TYPE eco_fleet_co2_grams gauge\neco_fleet_co2_grams{class=\"all\"} 30\n"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("eco_fleet_co2_grams{class=\"av\"} 10\n"), std::string::npos);
  EXPECT_NE(m.find("eco_fleet_vehicles_in_network{class=\"all\"} 4\n"), std::string::npos);
  EXPECT_NE(m.find("eco_service_up{service=\"sim \\\"1\\\"\"} 0\n"), std::string::npos) << m;
  EXPECT_NE(m.find("eco_lockstep_commands_missed 2\n"), std::string::npos);
  EXPECT_NE(m.find("eco_dashboard_streams 2\n"), std::string::npos);
  EXPECT_NE(m.find("eco_dashboard_streams_dropped_total 1\n"), std::string::npos);
  EXPECT_NE(m.find("policy=\"nominal\",policy_version=\"2\"} 1\n"), std::string::npos) << m;
  // No last_seen sample for a service never heard.
  EXPECT_EQ(m.find("eco_service_last_seen_seconds{service=\"sim"), std::string::npos);
  // Every sample line belongs to a family declared before it.
  std::istringstream lines(m);
  std::string line, family;
  while (std::getline(lines, line)) {
    if (line.rfind("# TYPE ", 0) == 0) family = line.substr(7, line.find(' ', 7) - 7);
    if (line.empty() || line[0] == '#') continue;
    EXPECT_EQ(line.rfind(family, 0), 0u) << line;
  }
}

TEST(WebAssets, ThePageAndTheChartLibraryWithItsLicence) {
  for (const char* path : {"/index.html", "/dashboard.js", "/dashboard.css",
                           "/vendor/uplot/uPlot.iife.min.js", "/vendor/uplot/LICENSE"}) {
    const WebAsset* a = find_web_asset(path);
    ASSERT_NE(a, nullptr) << path;
    EXPECT_FALSE(a->body.empty()) << path;
  }
  EXPECT_EQ(find_web_asset("/../CMakeLists.txt"), nullptr);
  EXPECT_EQ(content_type_of("/index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(content_type_of("/x.js"), "text/javascript; charset=utf-8");
  EXPECT_NE(find_web_asset("/vendor/uplot/LICENSE")->body.find("MIT"), std::string::npos);
}

}  // namespace
}  // namespace eco::dashboard
