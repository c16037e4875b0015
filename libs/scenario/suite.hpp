#pragma once
// A scenario suite file: how many approaches, from which ranges, with which demand and signal
// settings. Loading validates every value; see configs/scenarios/paper.yaml for the schema.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/context.hpp"

namespace eco::scenario {

struct Interval {
  double min = 0.0;
  double max = 0.0;
};

struct ContextRanges {
  Interval lane_length_m{75, 400};
  Interval inflow_veh_h{675, 900};
  Interval speed_limit_m_s{10, 15};
  Interval lanes{1, 3};
  Interval green_s{25, 30};
  Interval red_s{25, 30};
  std::vector<LeftTurn> left_turns{LeftTurn::none, LeftTurn::protected_, LeftTurn::unprotected};
};

struct TurnShares {
  double left = 0.1;
  double straight = 0.8;
  double right = 0.1;
};

// A vehicle type on SUMO's IDM: the human drivers', and the AVs' where SUMO drives them.
struct DriverModel {
  double accel_m_s2 = 2.6;
  double decel_m_s2 = 4.5;
  double emergency_decel_m_s2 = 9.0;
  double tau_s = 1.0;
  double min_gap_m = 2.5;
  double delta = 4.0;
  double length_m = 5.0;
  double speed_factor_dev = 0.1;  // humans' desired speed = limit × N(1, dev), cut to ±2 dev;
                                  // AVs' desired speed is the limit
  // SUMO's IDM integrates its acceleration in sub-steps of this length within each simulation
  // step (SUMO's `stepping`).
  double stepping_s = 0.25;
};

struct SignalSettings {
  double yellow_s = 3.0;
  double all_red_s = 2.0;  // after every yellow: lets vehicles that entered on yellow clear
  double protected_left_green_s = 7.0;
  double min_side_green_s = 5.0;
};

struct SuiteConfig {
  std::string name;
  std::uint64_t seed = 0;
  int approaches = 600;
  double test_fraction = 0.2;
  std::vector<double> penetrations{0.2, 1.0};
  ContextRanges context;
  TurnShares turns;
  double side_inflow_veh_h = 300.0;  // per lane, on each of the two side streets
  double side_length_m = 150.0;
  double side_speed_limit_m_s = 13.89;
  double demand_duration_s = 1100.0;  // arrivals are generated over [0, demand_duration_s)
  SignalSettings signal;
  DriverModel human;
  // The AVs' SUMO type, what drives them wherever their controller leaves them to SUMO (and the
  // whole way under IDM). By default the humans': uncontrolled AVs are then exactly human
  // drivers, and the IDM baseline at any penetration is an all-human fleet. A suite that gives
  // the AVs other parameters (`av_driver:`) finds that all-human baseline at penetration 0.
  DriverModel av;
  std::filesystem::path source;  // the file it was read from
};

// Reads and validates a suite file; throws eco::config::ConfigError naming file, key and range.
SuiteConfig load_suite(const std::filesystem::path& file);

}  // namespace eco::scenario
