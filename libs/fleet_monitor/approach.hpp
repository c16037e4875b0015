#pragma once
// Which approach a lane belongs to: the grouping of the per-approach totals.
#include <string>
#include <string_view>

namespace eco::fleet_monitor {

// SUMO lane ids are "<edge>_<index>": the approach is the edge, the part before the last '_'
// ("W_in_1" → "W_in"). Internal lanes, ":<junction>_<link>_<index>", belong to no approach:
// they count toward their junction, written ":<junction>" (":C_4_0" → ":C"), so that the time a
// vehicle spends crossing is not charged to whichever leg it came from. A lane id without '_'
// is its own group.
std::string approach_of(std::string_view lane_id);

}  // namespace eco::fleet_monitor
