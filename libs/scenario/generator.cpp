#include "scenario/generator.hpp"

#include <atomic>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "common/files.hpp"
#include "common/process.hpp"
#include "common/progress.hpp"
#include "scenario/intersection.hpp"
#include "scenario/routes.hpp"
#include "scenario/sampling.hpp"

namespace eco::scenario {
namespace {

namespace fs = std::filesystem;

// Bumped whenever the generated files change for the same suite, so old folders are rebuilt.
constexpr const char* kGeneratorVersion = "eco-scenarios 1";

struct FileContent {
  fs::path relative;
  std::string text;
};

std::string fingerprint(const std::vector<FileContent>& files,
                        const std::vector<std::string>& netconvert) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ULL;
    }
    h ^= 0xff;
    h *= 0x100000001b3ULL;
  };
  mix(kGeneratorVersion);
  for (const auto& word : netconvert) mix(word);
  for (const auto& f : files) {
    mix(f.relative.string());
    mix(f.text);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// netconvert stamps its output with the wall-clock time; dropping that header comment is what
// makes the same suite produce byte-identical networks.
std::string strip_generated_header(const std::string& xml) {
  const auto begin = xml.find("<!-- generated on");
  if (begin == std::string::npos) return xml;
  auto end = xml.find("-->", begin);
  if (end == std::string::npos) return xml;
  end += 3;
  while (end < xml.size() && (xml[end] == '\n' || xml[end] == '\r')) ++end;
  return xml.substr(0, begin) + xml.substr(end);
}

std::string sumocfg_xml(const std::string& net, const std::string& routes) {
  std::string out = "<configuration>\n    <input>\n        <net-file value=\"" + net +
                    "\"/>\n        <route-files value=\"" + routes + "\"/>\n    </input>\n";
  out += "    <processing>\n";
  const auto options = episode_sumo_options(0.5);
  for (std::size_t i = 0; i + 1 < options.size(); i += 2) {
    out += "        <" + options[i].substr(2) + " value=\"" + options[i + 1] + "\"/>\n";
  }
  return out + "    </processing>\n</configuration>\n";
}

void run_checked(const std::vector<std::string>& argv, const fs::path& cwd,
                 const std::string& what) {
  const ProcessResult r = run_process(argv, cwd);
  if (r.exit_code != 0 || r.output.find("Error:") != std::string::npos) {
    throw std::runtime_error(what + " failed (exit " + std::to_string(r.exit_code) +
                             "): " + r.output);
  }
}

// The netconvert run that turns the plain XML into the network. Its options are part of each
// approach's stamp: changing one rebuilds the networks it shapes.
std::vector<std::string> netconvert_command() {
  return {"netconvert", "--node-files", "approach.nod.xml", "--edge-files", "approach.edg.xml",
          "--connection-files", "approach.con.xml", "--tllogic-files", "approach.tll.xml",
          "--output-file", "net.raw.xml", "--no-turnarounds", "true",
          "--offset.disable-normalization", "true", "--xml-validation", "never",
          // Corners of 6 m instead of 4 m: the junction grows enough that the two opposing
          // protected lefts, which share the arrow, pass beside each other instead of crossing.
          "--default.junctions.radius", "6", "--no-warnings", "true"};
}

struct ApproachResult {
  bool built = false;
  std::vector<ScenarioEntry> scenarios;
};

ApproachResult build_approach(const SuiteConfig& suite, const ApproachContext& c, bool is_test,
                              const fs::path& out_dir) {
  const Intersection x = design_intersection(c, suite);
  std::vector<FileContent> files = {
      {"approach.nod.xml", nodes_xml(x)},
      {"approach.edg.xml", edges_xml(x)},
      {"approach.con.xml", connections_xml(x)},
      {"approach.tll.xml", traffic_lights_xml(x)},
  };
  ApproachResult result;
  const fs::path dir = out_dir / c.id;
  for (double p : suite.penetrations) {
    const std::string tag = penetration_tag(p);
    files.push_back({fs::path(tag) / "routes.rou.xml", routes_xml(c, x, suite, p, 0)});
    files.push_back(
        {fs::path(tag) / "scenario.sumocfg", sumocfg_xml("../net.net.xml", "routes.rou.xml")});
    ScenarioEntry e;
    e.scenario_id = scenario_id(c.id, p);
    e.context = c;
    e.penetration = p;
    e.split = is_test ? "test" : "train";
    e.phase_count = approach_phase_count(c);
    e.yellow_s = suite.signal.yellow_s;
    e.cycle_s = x.cycle_s();
    e.demand_duration_s = suite.demand_duration_s;
    e.approach_edge = kApproachEdge;
    e.tls_id = kJunctionId;
    e.net_file = dir / "net.net.xml";
    e.route_file = dir / tag / "routes.rou.xml";
    e.sumocfg_file = dir / tag / "scenario.sumocfg";
    result.scenarios.push_back(std::move(e));
  }
  const std::string stamp = fingerprint(files, netconvert_command());
  const fs::path stamp_file = dir / "stamp";
  if (fs::exists(stamp_file) && fs::exists(dir / "net.net.xml") &&
      read_text_file(stamp_file) == stamp + "\n") {
    return result;
  }

  const fs::path staging = staging_path(dir);
  fs::remove_all(staging);
  try {
    for (const auto& f : files) {
      fs::create_directories((staging / f.relative).parent_path());
      std::ofstream(staging / f.relative, std::ios::binary) << f.text;
    }
    run_checked(netconvert_command(), staging, c.id + ": netconvert");
    write_file_atomically(staging / "net.net.xml",
                          strip_generated_header(read_text_file(staging / "net.raw.xml")));
    fs::remove(staging / "net.raw.xml");
    // Load the network with the first penetration's demand once, as SUMO itself would.
    const std::string tag = penetration_tag(suite.penetrations.front());
    run_checked({"sumo", "--net-file", "net.net.xml", "--route-files", tag + "/routes.rou.xml",
                 "--end", "30", "--no-step-log", "true", "--xml-validation", "never",
                 "--duration-log.disable", "true"},
                staging, c.id + ": loading the network in sumo");
    std::ofstream(staging / "stamp") << stamp << "\n";
    fs::remove_all(dir);
    fs::rename(staging, dir);
  } catch (...) {
    fs::remove_all(staging);
    throw;
  }
  result.built = true;
  return result;
}

}  // namespace

std::vector<std::string> episode_sumo_options(double step_length_s) {
  char step[32];
  std::snprintf(step, sizeof step, "%g", step_length_s);
  return {"--step-length",      step,   "--time-to-teleport",          "-1",
          "--collision.action", "warn", "--collision.check-junctions", "true",
          "--xml-validation",   "never"};
}

GenerateReport generate_suite(const SuiteConfig& suite, const GenerateOptions& options) {
  const int count =
      options.limit > 0 ? std::min(options.limit, suite.approaches) : suite.approaches;
  const auto approaches = sample_approaches(suite, count);
  const auto is_test = test_split(suite);
  fs::create_directories(options.out_dir);

  std::vector<ApproachResult> results(approaches.size());
  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::string first_error;
  Progress progress(approaches.size(), "approaches", options.progress);
  const auto work = [&] {
    for (std::size_t i = next++; i < approaches.size(); i = next++) {
      {
        std::lock_guard lock(error_mutex);
        if (!first_error.empty()) return;
      }
      try {
        results[i] = build_approach(suite, approaches[i], is_test[i], options.out_dir);
      } catch (const std::exception& e) {
        std::lock_guard lock(error_mutex);
        if (first_error.empty()) first_error = e.what();
      }
      progress.advance();
    }
  };
  std::vector<std::thread> workers;
  for (int j = 1; j < std::max(1, options.jobs); ++j) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  progress.finish();
  if (!first_error.empty()) throw std::runtime_error(first_error);

  GenerateReport report;
  for (auto& r : results) {
    (r.built ? report.approaches_built : report.approaches_up_to_date)++;
    for (auto& s : r.scenarios) report.scenarios.push_back(std::move(s));
  }
  write_file_atomically(options.out_dir / "suite.yaml", read_text_file(suite.source));
  write_catalog(options.out_dir / "catalog.csv", report.scenarios);
  return report;
}

}  // namespace eco::scenario
