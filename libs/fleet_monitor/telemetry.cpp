#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

std::string_view to_string(VehicleKind kind) { return kind == VehicleKind::av ? "av" : "human"; }

}  // namespace eco::fleet_monitor
