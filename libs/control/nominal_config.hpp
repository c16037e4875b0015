#pragma once
// The `nominal:` section of evaluation and policy configs, read the same way everywhere so the
// deployed policy drives exactly like the evaluated one.
#include <string>

#include "config/yaml_section.hpp"
#include "control/nominal.hpp"

namespace eco::control {

NominalParams read_nominal_params(const config::Section& nominal, double step_s);

// Every parameter as one `key=value` line, in a fixed order with exact values: what a policy file
// records of the nominal controller it was trained on, so that a policy never runs on another
// (rl::Actor::from_bundle).
std::string describe_nominal(const NominalParams& params);

// A description without the keys that decide only who drives an AV in IDM mode (idm_mode,
// merge_watch_m). The observation does not depend on them, nor does a policy that never hands
// the AV to the nominal controller (MTL): such a policy runs the same under either setting.
std::string observed_nominal(const std::string& description);

// The keys whose values differ between two descriptions, as "key: A, here B"; empty when they
// agree. A key only one of them has counts as differing.
std::string nominal_differences(const std::string& trained, const std::string& here);

}  // namespace eco::control
