#include "scenario/context.hpp"

#include <stdexcept>
#include <string>

namespace eco::scenario {

std::string_view to_string(LeftTurn left_turn) {
  switch (left_turn) {
    case LeftTurn::none:
      return "none";
    case LeftTurn::protected_:
      return "protected";
    case LeftTurn::unprotected:
      return "unprotected";
  }
  return "none";
}

LeftTurn parse_left_turn(std::string_view text) {
  if (text == "none") return LeftTurn::none;
  if (text == "protected") return LeftTurn::protected_;
  if (text == "unprotected") return LeftTurn::unprotected;
  throw std::invalid_argument("left_turn '" + std::string(text) +
                              "' is not one of none|protected|unprotected");
}

int approach_phase_count(const ApproachContext& context) {
  return context.left_turn == LeftTurn::protected_ ? 2 : 1;
}

}  // namespace eco::scenario
