#pragma once
// The table eco-eval prints: per method and penetration, means over the evaluated scenarios.
#include <string>
#include <vector>

#include "eval/result_row.hpp"

namespace eco::eval {

std::string summary_table(const std::vector<EvalRow>& rows);

}  // namespace eco::eval
