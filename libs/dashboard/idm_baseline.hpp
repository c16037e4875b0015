#pragma once
// The human-driver (IDM) baseline the dashboard draws as a reference line: the `idm` rows of an
// eco-eval result CSV, by scenario (seeds averaged, as eco-eval's summary does per scenario).
// eco-eval counts the studied approach's whole trips, the monitor every whole trip: the line is
// the scenario's reference level, not a like-for-like total.
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace eco::dashboard {

class BaselineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IdmBaseline {
  std::string scenario_id;
  int seeds = 0;  // rows averaged
  double co2_g_per_veh = 0.0;
  double mean_speed_m_s = 0.0;
  double throughput_veh_h = 0.0;
};

class IdmBaselines {
 public:
  IdmBaselines() = default;
  // Throws BaselineError naming the file (and line) for a missing column or a bad number; a
  // file without any idm row is an error too, as it cannot be what was meant.
  static IdmBaselines load(const std::filesystem::path& file);

  std::optional<IdmBaseline> find(const std::string& scenario_id) const;
  std::size_t size() const { return by_scenario_.size(); }

 private:
  std::map<std::string, IdmBaseline> by_scenario_;
};

}  // namespace eco::dashboard
