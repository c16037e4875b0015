#include "dashboard/idm_baseline.hpp"

#include "common/csv.hpp"

namespace eco::dashboard {

IdmBaselines IdmBaselines::load(const std::filesystem::path& file) {
  IdmBaselines out;
  try {
    const csv::Table t = csv::read_file(file);
    const std::size_t scenario = t.column("scenario_id");
    const std::size_t method = t.column("method");
    const std::size_t co2 = t.column("co2_g_per_veh");
    const std::size_t speed = t.column("mean_speed_m_s");
    const std::size_t throughput = t.column("throughput_veh_h");
    for (std::size_t r = 0; r < t.size(); ++r) {
      if (t.cell(r, method) != "idm") continue;
      IdmBaseline& b = out.by_scenario_[t.cell(r, scenario)];
      b.scenario_id = t.cell(r, scenario);
      // Running means over the seeds of the scenario.
      const double n = ++b.seeds;
      b.co2_g_per_veh += (t.number(r, co2) - b.co2_g_per_veh) / n;
      b.mean_speed_m_s += (t.number(r, speed) - b.mean_speed_m_s) / n;
      b.throughput_veh_h += (t.number(r, throughput) - b.throughput_veh_h) / n;
    }
  } catch (const csv::CsvError& e) {
    throw BaselineError(std::string("IDM baseline: ") + e.what());
  }
  if (out.by_scenario_.empty()) {
    throw BaselineError("IDM baseline: " + file.string() +
                        " has no row with method 'idm' (an eco-eval --method idm result file)");
  }
  return out;
}

std::optional<IdmBaseline> IdmBaselines::find(const std::string& scenario_id) const {
  const auto it = by_scenario_.find(scenario_id);
  if (it == by_scenario_.end()) return std::nullopt;
  return it->second;
}

}  // namespace eco::dashboard
