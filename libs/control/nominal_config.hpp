#pragma once
// The `nominal:` section of evaluation and policy configs, read the same way everywhere so the
// deployed policy drives exactly like the evaluated one.
#include "config/yaml_section.hpp"
#include "control/nominal.hpp"

namespace eco::control {

NominalParams read_nominal_params(const config::Section& nominal, double step_s);

}  // namespace eco::control
