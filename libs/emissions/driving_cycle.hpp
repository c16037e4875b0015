#pragma once
// A driving cycle: a vehicle's speed over time, read from CSV, the way emissions are computed
// offline for one vehicle (as SUMO's emissionsDrivingCycle does for its own models).
#include <filesystem>
#include <vector>

#include "common/csv.hpp"

namespace eco::emissions {

struct CycleSample {
  double t_s = 0.0;
  double speed_m_per_s = 0.0;
  double accel_m_per_s2 = 0.0;
  double grade_pct = 0.0;
};

struct DrivingCycle {
  std::vector<CycleSample> samples;  // at least two, strictly increasing in time
  bool accel_derived = false;        // the file had no accel column
};

// Reads columns t, speed_m_s and optionally accel_m_s2 and grade_pct (0 when absent); any other
// column is refused, so a misspelt accel column is not silently replaced by derived values.
// Times must be strictly increasing, speeds non-negative, every value finite. Faults throw
// eco::csv::CsvError naming file, line and column.
DrivingCycle read_driving_cycle(const std::filesystem::path& file);
DrivingCycle driving_cycle_from_table(const csv::Table& table);

// Forward differences a_i = (v_{i+1} - v_i) / (t_{i+1} - t_i); the last sample repeats the one
// before. See driving_cycle.cpp for why forward.
void derive_accelerations(std::vector<CycleSample>& samples);

}  // namespace eco::emissions
