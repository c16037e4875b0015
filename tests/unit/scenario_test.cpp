#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "config/yaml_section.hpp"
#include "scenario/intersection.hpp"
#include "scenario/routes.hpp"
#include "scenario/sampling.hpp"
#include "scenario/suite.hpp"

namespace eco::scenario {
namespace {

const std::filesystem::path kPaperSuite =
    std::filesystem::path(ECO_SOURCE_DIR) / "configs" / "scenarios" / "paper.yaml";

std::string paper_text() {
  std::ifstream in(kPaperSuite);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Loads the paper suite with one line replaced, through a temporary file.
std::string load_error(const std::string& from, const std::string& to) {
  std::string text = paper_text();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const auto file = std::filesystem::temp_directory_path() / "eco_bad_suite.yaml";
  std::ofstream(file) << text;
  try {
    load_suite(file);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Suite, PaperSuiteLoads) {
  const SuiteConfig s = load_suite(kPaperSuite);
  EXPECT_EQ(s.approaches, 600);
  EXPECT_EQ(s.penetrations, (std::vector<double>{0.2, 1.0}));
  EXPECT_EQ(s.context.lane_length_m.min, 75);
  EXPECT_EQ(s.context.left_turns.size(), 3u);
}

TEST(Suite, OutOfRangeValueNamesFileKeyAndRange) {
  const auto m =
      load_error("lane_length_m: {min: 75, max: 400}", "lane_length_m: {min: 75, max: 5000}");
  EXPECT_NE(m.find("eco_bad_suite.yaml:"), std::string::npos) << m;
  EXPECT_NE(m.find("context.lane_length_m.max"), std::string::npos) << m;
  EXPECT_NE(m.find("[20, 2000]"), std::string::npos) << m;
  const auto stepping = load_error("stepping_s: 0.25", "stepping_s: 0");
  EXPECT_NE(stepping.find("human_driver.stepping_s"), std::string::npos) << stepping;
  EXPECT_NE(stepping.find("[0.01, 1]"), std::string::npos) << stepping;
}

TEST(Suite, UnknownKeyIsRefused) {
  const auto m = load_error("approaches: 600", "approaches: 600\napproachs: 10");
  EXPECT_NE(m.find("unknown key 'approachs'"), std::string::npos) << m;
}

TEST(Suite, MissingKeyIsRefused) {
  const auto m = load_error("name: paper\n", "");
  EXPECT_NE(m.find("'name': missing"), std::string::npos) << m;
}

TEST(Suite, WrongTypeIsRefused) {
  const auto m = load_error("approaches: 600", "approaches: many");
  EXPECT_NE(m.find("expected a number"), std::string::npos) << m;
  EXPECT_NE(load_error("lanes: {min: 1, max: 3}", "lanes: {min: 1.5, max: 3}").find("whole"),
            std::string::npos);
}

TEST(Suite, InconsistentValuesAreRefused) {
  EXPECT_NE(load_error("green_s: {min: 25, max: 30}", "green_s: {min: 31, max: 30}")
                .find("min must not exceed max"),
            std::string::npos);
  EXPECT_NE(load_error("left: 0.1, straight: 0.8", "left: 0.3, straight: 0.8").find("add up"),
            std::string::npos);
  EXPECT_NE(load_error("left_turn: [none, protected, unprotected]", "left_turn: [sometimes]")
                .find("none|protected|unprotected"),
            std::string::npos);
  EXPECT_NE(load_error("penetrations: [0.2, 1.0]", "penetrations: [0.2, 1.5]").find("[0, 1]"),
            std::string::npos);
}

TEST(Sampling, EveryApproachLiesInTheContextRanges) {
  const SuiteConfig s = load_suite(kPaperSuite);
  const auto all = sample_approaches(s, s.approaches);
  std::set<int> lanes;
  std::set<LeftTurn> turns;
  for (const auto& a : all) {
    EXPECT_GE(a.lane_length_m, 75);
    EXPECT_LE(a.lane_length_m, 400);
    EXPECT_GE(a.inflow_veh_h, 675);
    EXPECT_LE(a.inflow_veh_h, 900);
    EXPECT_GE(a.speed_limit_m_s, 10);
    EXPECT_LE(a.speed_limit_m_s, 15);
    EXPECT_GE(a.green_s, 25);
    EXPECT_LE(a.green_s, 30);
    EXPECT_GE(a.red_s, 25);
    EXPECT_LE(a.red_s, 30);
    lanes.insert(a.lanes);
    turns.insert(a.left_turn);
  }
  EXPECT_EQ(lanes, (std::set<int>{1, 2, 3}));
  EXPECT_EQ(turns.size(), 3u);
}

TEST(Sampling, DeterministicAndPrefixStable) {
  const SuiteConfig s = load_suite(kPaperSuite);
  const auto a = sample_approaches(s, 50);
  const auto b = sample_approaches(s, 600);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].lane_length_m, b[i].lane_length_m);
    EXPECT_EQ(a[i].inflow_veh_h, b[i].inflow_veh_h);
    EXPECT_EQ(a[i].left_turn, b[i].left_turn);
  }
  SuiteConfig other = s;
  other.seed += 1;
  EXPECT_NE(sample_approach(other, 0).lane_length_m, sample_approach(s, 0).lane_length_m);
}

TEST(Sampling, HoldsOutTheStatedShare) {
  const SuiteConfig s = load_suite(kPaperSuite);
  const auto split = test_split(s);
  EXPECT_EQ(std::count(split.begin(), split.end(), true), 120);
  EXPECT_EQ(split, test_split(s));
}

// Seconds of each signal colour the studied approach's through movement sees per cycle.
std::map<char, double> through_colours(const Intersection& x) {
  const auto link = std::find_if(x.links.begin(), x.links.end(), [](const Link& l) {
    return l.from_edge == kApproachEdge && l.movement == Movement::straight;
  });
  std::map<char, double> seconds;
  for (const auto& p : x.phases)
    seconds[static_cast<char>(std::tolower(p.state[link->index]))] += p.duration_s;
  return seconds;
}

TEST(Intersection, ProgramGivesTheStatedGreenAndRed) {
  SuiteConfig s = load_suite(kPaperSuite);
  for (LeftTurn lt : {LeftTurn::none, LeftTurn::protected_, LeftTurn::unprotected}) {
    ApproachContext c;
    c.lanes = 2;
    c.green_s = 27;
    c.red_s = 29;
    c.lane_length_m = 200;
    c.speed_limit_m_s = 12;
    c.inflow_veh_h = 800;
    c.left_turn = lt;
    const Intersection x = design_intersection(c, s);
    auto colours = through_colours(x);
    EXPECT_EQ(colours['g'], 27) << to_string(lt);
    EXPECT_EQ(colours['y'], s.signal.yellow_s) << to_string(lt);
    EXPECT_EQ(colours['r'], 29) << to_string(lt);
    EXPECT_EQ(x.cycle_s(), 27 + 29 + s.signal.yellow_s);
    for (const auto& p : x.phases) EXPECT_EQ(p.state.size(), x.links.size());
  }
}

// An approach inside the paper's ranges; the left-turn treatment is the caller's.
ApproachContext example_approach(int lanes) {
  ApproachContext c;
  c.lanes = lanes;
  c.green_s = 25;
  c.red_s = 25;
  c.lane_length_m = 100;
  c.speed_limit_m_s = 10;
  c.inflow_veh_h = 700;
  return c;
}

TEST(Intersection, LeftTurnTreatmentShapesTheApproach) {
  SuiteConfig s = load_suite(kPaperSuite);
  ApproachContext c = example_approach(1);
  const auto lefts_from_approach = [&](LeftTurn lt) {
    c.left_turn = lt;
    const Intersection x = design_intersection(c, s);
    std::vector<Link> lefts;
    for (const auto& l : x.links) {
      if (l.from_edge == kApproachEdge && l.movement == Movement::left) lefts.push_back(l);
    }
    return std::make_pair(x, lefts);
  };
  EXPECT_TRUE(lefts_from_approach(LeftTurn::none).second.empty());
  {
    auto [x, lefts] = lefts_from_approach(LeftTurn::unprotected);
    ASSERT_EQ(lefts.size(), 1u);
    EXPECT_EQ(lefts[0].from_lane, 0);  // shares the single lane
    // Permissive: lower-case green, yielding, whenever the through movement is green.
    for (const auto& p : x.phases) {
      if (p.name == "approach green") {
        EXPECT_EQ(p.state[lefts[0].index], 'g');
      }
    }
  }
  {
    auto [x, lefts] = lefts_from_approach(LeftTurn::protected_);
    ASSERT_EQ(lefts.size(), 1u);
    EXPECT_EQ(lefts[0].from_lane, 1);  // its own lane
    EXPECT_EQ(x.legs[0].lanes(), 2);
    double arrow = 0;
    for (const auto& p : x.phases) {
      if (p.state[lefts[0].index] == 'G') arrow += p.duration_s;
      EXPECT_NE(p.state[lefts[0].index], 'g');  // never permissive
    }
    EXPECT_EQ(arrow, s.signal.protected_left_green_s);
  }
}

// Side streets only carry the approach's red: no left turns, whose permissive waits inside the
// junction were what SUMO reported as junction collisions.
TEST(Intersection, SideStreetsTurnRightOrGoStraight) {
  SuiteConfig s = load_suite(kPaperSuite);
  ApproachContext c = example_approach(2);
  for (LeftTurn lt : {LeftTurn::none, LeftTurn::unprotected, LeftTurn::protected_}) {
    c.left_turn = lt;
    const Intersection x = design_intersection(c, s);
    int side_links = 0;
    for (const auto& l : x.links) {
      if (l.leg != "N" && l.leg != "S") continue;
      ++side_links;
      EXPECT_NE(l.movement, Movement::left) << l.leg << " " << to_string(lt);
    }
    EXPECT_EQ(side_links, 4) << to_string(lt);  // right and straight from each
    for (const auto& leg : x.legs) {
      if (!leg.arterial) {
        EXPECT_EQ(leg.lanes(), 1) << leg.name;
      }
    }
  }
}

struct Vehicle {
  std::string id, type, depart;
};

std::vector<Vehicle> vehicles(const std::string& xml) {
  static const std::regex re(
      "<vehicle id=\"([^\"]+)\" type=\"([^\"]+)\" route=\"[^\"]+\" depart=\"([^\"]+)\"");
  std::vector<Vehicle> out;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator();
       ++it) {
    out.push_back({(*it)[1], (*it)[2], (*it)[3]});
  }
  return out;
}

TEST(Routes, DeterministicCommonRandomNumbers) {
  const SuiteConfig s = load_suite(kPaperSuite);
  const ApproachContext c = sample_approach(s, 3);
  const Intersection x = design_intersection(c, s);
  const std::string low = routes_xml(c, x, s, 0.2, 0);
  EXPECT_EQ(low, routes_xml(c, x, s, 0.2, 0));
  EXPECT_NE(low, routes_xml(c, x, s, 0.2, 1));
  const auto v20 = vehicles(low);
  const auto v100 = vehicles(routes_xml(c, x, s, 1.0, 0));
  ASSERT_EQ(v20.size(), v100.size());
  int avs20 = 0, approach = 0;
  for (std::size_t i = 0; i < v20.size(); ++i) {
    EXPECT_EQ(v20[i].id, v100[i].id);  // same arrivals at both penetrations
    EXPECT_EQ(v20[i].depart, v100[i].depart);
    const bool on_approach = v20[i].id.rfind("W", 0) == 0;
    approach += on_approach;
    EXPECT_EQ(v100[i].type, on_approach ? kAvType : kHumanType);
    if (v20[i].type == kAvType) {
      ++avs20;
      EXPECT_TRUE(on_approach);  // AVs only on the studied approach, nested in the 100 % set
    }
  }
  EXPECT_NEAR(static_cast<double>(avs20) / approach, 0.2, 0.06);
}

// Humans and AVs share the suite's IDM by default, its sub-step length included, so that an AV
// left to SUMO drives exactly as a human would.
TEST(Routes, BothVehicleTypesCarryTheSuitesIdm) {
  const SuiteConfig s = load_suite(kPaperSuite);
  ASSERT_DOUBLE_EQ(s.human.stepping_s, 0.25);
  const ApproachContext c = sample_approach(s, 3);
  const std::string xml = routes_xml(c, design_intersection(c, s), s, 0.2, 0);
  static const std::regex re("<vType id=\"([^\"]+)\"[^>]* stepping=\"([^\"]+)\"");
  std::set<std::string> types;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator();
       ++it) {
    types.insert((*it)[1]);
    EXPECT_EQ((*it)[2], "0.250") << (*it)[1];
  }
  EXPECT_EQ(types, (std::set<std::string>{kHumanType, kAvType}));
}

// A suite may give the AVs a SUMO type of their own (av_driver:), over the humans' keys.
TEST(Routes, AnAvDriverSectionGivesTheAvsTheirOwnIdm) {
  std::string text = paper_text();
  const std::string from =
      "human_driver:               # SUMO's IDM; SUMO's defaults\n  accel_m_s2: 2.6";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "human_driver:\n  accel_m_s2: 0.74");
  text += "\nav_driver:\n  accel_m_s2: 2.6\n  tau_s: 0.8\n";
  const auto file = std::filesystem::temp_directory_path() / "eco_av_driver_suite.yaml";
  std::ofstream(file) << text;
  const SuiteConfig s = load_suite(file);
  EXPECT_DOUBLE_EQ(s.human.accel_m_s2, 0.74);
  EXPECT_DOUBLE_EQ(s.av.accel_m_s2, 2.6);
  EXPECT_DOUBLE_EQ(s.av.tau_s, 0.8);
  EXPECT_DOUBLE_EQ(s.av.decel_m_s2, s.human.decel_m_s2);  // the humans' where not given
  const ApproachContext c = sample_approach(s, 3);
  const std::string xml = routes_xml(c, design_intersection(c, s), s, 0.2, 0);
  static const std::regex re(
      "<vType id=\"([^\"]+)\"[^>]* accel=\"([^\"]+)\"[^>]* tau=\"([^\"]+)\"");
  std::map<std::string, std::pair<std::string, std::string>> types;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator();
       ++it) {
    types[(*it)[1]] = {(*it)[2], (*it)[3]};
  }
  EXPECT_EQ(types[kHumanType], std::make_pair(std::string("0.740"), std::string("1.000")));
  EXPECT_EQ(types[kAvType], std::make_pair(std::string("2.600"), std::string("0.800")));

  // Without the section the AVs share the humans' type, the suite's default.
  EXPECT_DOUBLE_EQ(load_suite(kPaperSuite).av.accel_m_s2, load_suite(kPaperSuite).human.accel_m_s2);
  // The AVs' desired speed is the limit: a speed spread for them is refused by name.
  const auto m =
      load_error("min_side_green_s: 5", "min_side_green_s: 5\nav_driver:\n  speed_factor_dev: 0.1");
  EXPECT_NE(m.find("unknown key 'av_driver.speed_factor_dev'"), std::string::npos) << m;
  // A deceleration above the emergency deceleration it inherits is refused by name.
  const auto e =
      load_error("min_side_green_s: 5", "min_side_green_s: 5\nav_driver:\n  decel_m_s2: 6");
  EXPECT_NE(e.find("av_driver.emergency_decel_m_s2"), std::string::npos) << e;
}

TEST(Routes, ArrivalRateMatchesInflow) {
  const SuiteConfig s = load_suite(kPaperSuite);
  const ApproachContext c = sample_approach(s, 7);
  const Intersection x = design_intersection(c, s);
  int approach = 0;
  for (const auto& v : vehicles(routes_xml(c, x, s, 0.2, 0))) approach += v.id.rfind("W", 0) == 0;
  const double expected = c.inflow_veh_h * c.lanes * s.demand_duration_s / 3600.0;
  EXPECT_NEAR(approach, expected, 4.0 * std::sqrt(expected));  // Poisson: 4 standard deviations
}

}  // namespace
}  // namespace eco::scenario
