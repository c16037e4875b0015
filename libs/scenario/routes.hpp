#pragma once
// Demand of one scenario as a SUMO route file: Poisson arrivals on every through lane of every
// leg, turns drawn by the suite's shares, humans on SUMO's IDM, and AVs (vehicle type `av`) drawn
// on the studied approach with probability = penetration.
//
// Common random numbers: arrivals, turns and speed factors depend on (suite seed, approach,
// episode seed) only, never on the penetration or the method; a vehicle is an AV when its own
// uniform draw falls below the penetration, so the AVs at 20 % are a subset of those at 100 %.
#include <string>

#include "scenario/context.hpp"
#include "scenario/intersection.hpp"
#include "scenario/suite.hpp"

namespace eco::scenario {

inline constexpr const char* kHumanType = "human";
inline constexpr const char* kAvType = "av";

std::string routes_xml(const ApproachContext& context, const Intersection& intersection,
                       const SuiteConfig& suite, double penetration, int episode_seed);

}  // namespace eco::scenario
