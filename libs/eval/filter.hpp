#pragma once
// `--filter` expressions over catalog columns: comma-separated conditions that must all hold,
// each `column OP value` with OP one of = != < <= > >=, e.g.
//   split=test,penetration=0.2,left_turn!=none,lane_length_m<200
// Numbers compare numerically, anything else as text.
#include <string>
#include <vector>

namespace eco::eval {

class ScenarioFilter {
 public:
  // Throws std::invalid_argument naming the bad condition or an unknown column.
  ScenarioFilter(const std::string& expression, const std::vector<std::string>& columns);
  bool matches(const std::vector<std::string>& row) const;

 private:
  struct Condition {
    std::size_t column;
    std::string op;
    std::string value;
  };
  std::vector<Condition> conditions_;
};

}  // namespace eco::eval
