#include "emissions/driving_cycle.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

namespace eco::emissions {
namespace {

constexpr std::string_view kTime = "t";
constexpr std::string_view kSpeed = "speed_m_s";
constexpr std::string_view kAccel = "accel_m_s2";
constexpr std::string_view kGrade = "grade_pct";

std::string at(const csv::Table& table, std::size_t row, std::string_view column) {
  // Line numbers count the header as line 1, as csv::Table::number does.
  return table.source() + ":" + std::to_string(row + 2) + ": column '" + std::string(column) +
         "': ";
}

}  // namespace

void derive_accelerations(std::vector<CycleSample>& samples) {
  // Forward rather than backward (emissionsDrivingCycle's default for --compute-a; its
  // --compute-a.forward is this one): row i is charged for the interval [t_i, t_{i+1}] (co2_g =
  // rate x time to the next row), and the acceleration that acts over that interval is the one
  // that takes v_i to v_{i+1}. A backward difference would charge a launch from standstill as
  // idling and attribute its acceleration to the following row.
  const std::size_t n = samples.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    samples[i].accel_m_per_s2 = (samples[i + 1].speed_m_per_s - samples[i].speed_m_per_s) /
                                (samples[i + 1].t_s - samples[i].t_s);
  }
  if (n >= 2) samples[n - 1].accel_m_per_s2 = samples[n - 2].accel_m_per_s2;
}

DrivingCycle driving_cycle_from_table(const csv::Table& table) {
  constexpr std::array<std::string_view, 4> known{kTime, kSpeed, kAccel, kGrade};
  for (const std::string& name : table.header()) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw csv::CsvError(table.source() + ": unknown column '" + name +
                          "'; expected t,speed_m_s[,accel_m_s2][,grade_pct]");
    }
  }
  const std::size_t t_col = table.column(std::string(kTime));
  const std::size_t speed_col = table.column(std::string(kSpeed));
  const bool has_accel = table.has_column(std::string(kAccel));
  const bool has_grade = table.has_column(std::string(kGrade));
  if (table.size() < 2) {
    throw csv::CsvError(table.source() + ": " + std::to_string(table.size()) +
                        " rows; a driving cycle needs at least two to define its time steps");
  }

  DrivingCycle cycle;
  cycle.accel_derived = !has_accel;
  cycle.samples.reserve(table.size());
  for (std::size_t row = 0; row < table.size(); ++row) {
    CycleSample s;
    s.t_s = table.number(row, t_col);
    if (row > 0 && !(s.t_s > cycle.samples.back().t_s)) {
      throw csv::CsvError(at(table, row, kTime) + table.cell(row, t_col) +
                          " is not after the previous time " + table.cell(row - 1, t_col) +
                          "; times must increase strictly");
    }
    s.speed_m_per_s = table.number(row, speed_col);
    if (s.speed_m_per_s < 0.0) {
      throw csv::CsvError(at(table, row, kSpeed) + table.cell(row, speed_col) +
                          " is negative; speeds are magnitudes");
    }
    if (has_accel) s.accel_m_per_s2 = table.number(row, std::string(kAccel));
    if (has_grade) s.grade_pct = table.number(row, std::string(kGrade));
    cycle.samples.push_back(s);
  }
  if (!has_accel) derive_accelerations(cycle.samples);
  return cycle;
}

DrivingCycle read_driving_cycle(const std::filesystem::path& file) {
  return driving_cycle_from_table(csv::read_file(file));
}

}  // namespace eco::emissions
