#include "fleet_monitor/approach.hpp"

namespace eco::fleet_monitor {
namespace {

std::string_view before_last_underscore(std::string_view id) {
  const auto cut = id.rfind('_');
  return cut == std::string_view::npos ? id : id.substr(0, cut);
}

}  // namespace

std::string approach_of(std::string_view lane_id) {
  if (!lane_id.empty() && lane_id.front() == ':') {
    // Lane → internal edge → junction; junction ids may hold '_' themselves, so cut from the end.
    const std::string_view edge = before_last_underscore(lane_id);
    const std::string_view junction = before_last_underscore(edge);
    return std::string(junction.size() > 1 ? junction : edge);
  }
  return std::string(before_last_underscore(lane_id));
}

}  // namespace eco::fleet_monitor
