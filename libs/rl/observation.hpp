#pragma once
// The eco-driving MDP's observation of one AV (the paper's s and c): its own state, the vehicles
// around it, its signal's phase and timing, and the approach's context, each scaled to about
// [-1, 2] before the learner's running normalisation. Built from a Perception alone, so the
// trainer's rollouts, the in-process evaluation and the deployed eco-policy observe alike.
#include <array>
#include <span>
#include <string_view>

#include "control/nominal.hpp"
#include "control/perception.hpp"

namespace eco::rl {

// Features, in order; kObservationSize of them. Changing them changes every policy file's
// input layout: bump kObservationLayout with it.
inline constexpr std::array<std::string_view, 38> kObservationFeatures = {
    // ego
    "speed", "distance_to_stop_line", "accel", "needs_lane_change", "lane_index",
    // six neighbours: present, bumper gap, speed
    "leader_present", "leader_gap", "leader_speed", "follower_present", "follower_gap",
    "follower_speed", "left_leader_present", "left_leader_gap", "left_leader_speed",
    "left_follower_present", "left_follower_gap", "left_follower_speed", "right_leader_present",
    "right_leader_gap", "right_leader_speed", "right_follower_present", "right_follower_gap",
    "right_follower_speed",
    // signal (SPaT): colour one-hot, times
    "signal_green", "signal_yellow", "signal_red", "signal_unknown", "time_to_change",
    "time_to_green", "green_duration",
    // context (lane, limit and the signal programme from SPaT)
    "lane_length", "speed_limit", "cycle_green", "cycle_red", "green_stages",
    // the nominal controller's proposal (a function of the above, given to ease learning)
    "nominal_accel", "nominal_glides", "nominal_defers"};
inline constexpr int kObservationSize = static_cast<int>(kObservationFeatures.size());
inline constexpr int kObservationLayout = 1;

// Writes the observation into `out` (kObservationSize floats); the nominal controller's action
// for this perception is passed in, having been computed by the caller anyway.
void encode_observation(const control::Perception& perception,
                        const control::NominalAction& nominal, std::span<float> out);

}  // namespace eco::rl
