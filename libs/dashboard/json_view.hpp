#pragma once
// The dashboard's JSON: one shape per thing, shared by the live stream, the JSON endpoints and
// the page (services/emission_monitor/web/dashboard.js reads exactly these keys).
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "dashboard/idm_baseline.hpp"
#include "fleet_monitor/emission_store.hpp"
#include "fleet_monitor/live_board.hpp"

namespace eco::dashboard {

// {tick, time_s, classes: {all|av|human: {co2_g, co2_rate_g_per_s, ...}}, commands_*}
nlohmann::json point_json(const fleet_monitor::SeriesPoint& point);
// {episode_id, points: [point_json...]}
nlohmann::json series_json(const std::string& episode_id,
                           const std::vector<fleet_monitor::SeriesPoint>& points);
// Every approach and junction (":C") of the totals: [{name, kind, co2_g, ...}], by name.
nlohmann::json approaches_json(const fleet_monitor::TotalsSnapshot& totals);
nlohmann::json baseline_json(const std::optional<IdmBaseline>& baseline);  // null when unknown
nlohmann::json services_json(const std::vector<fleet_monitor::ServiceStatus>& services);
nlohmann::json lockstep_json(const fleet_monitor::LockstepStatus& lockstep);

// The live view: episode, totals per class, approaches, health, baseline. A null frame (the
// monitor has not reported yet) gives {"sequence": 0, "episode": null}.
nlohmann::json frame_json(const fleet_monitor::FramePtr& frame, const IdmBaselines& baselines);

nlohmann::json episodes_json(const std::vector<fleet_monitor::EpisodeListing>& episodes);
// One stored episode: its row, its approaches and its baseline.
nlohmann::json episode_json(const fleet_monitor::EpisodeRecord& record,
                            const fleet_monitor::TotalsSnapshot& totals,
                            const IdmBaselines& baselines);

}  // namespace eco::dashboard
