#include "eval/filter.hpp"

#include <algorithm>
#include <charconv>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace eco::eval {
namespace {

std::optional<double> as_number(const std::string& text) {
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return x;
}

template <typename T>
bool compare(const T& a, const std::string& op, const T& b) {
  if (op == "=") return a == b;
  if (op == "!=") return a != b;
  if (op == "<") return a < b;
  if (op == "<=") return a <= b;
  if (op == ">") return a > b;
  return a >= b;
}

}  // namespace

ScenarioFilter::ScenarioFilter(const std::string& expression,
                               const std::vector<std::string>& columns) {
  std::stringstream parts(expression);
  std::string part;
  while (std::getline(parts, part, ',')) {
    if (part.empty()) continue;
    const auto at = part.find_first_of("=!<>");
    if (at == std::string::npos || at == 0) {
      throw std::invalid_argument("filter condition '" + part + "' is not 'column OP value'");
    }
    std::size_t op_len = 1;
    if (at + 1 < part.size() && part[at + 1] == '=') op_len = 2;
    const std::string op = part.substr(at, op_len);
    if (op == "!") throw std::invalid_argument("filter condition '" + part + "': use != ");
    const std::string name = part.substr(0, at);
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) {
      std::string known;
      for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
      throw std::invalid_argument("filter column '" + name + "' is not in the catalog (" + known +
                                  ")");
    }
    conditions_.push_back(
        {static_cast<std::size_t>(it - columns.begin()), op, part.substr(at + op_len)});
  }
}

bool ScenarioFilter::matches(const std::vector<std::string>& row) const {
  for (const auto& c : conditions_) {
    const std::string& cell = row[c.column];
    const auto a = as_number(cell);
    const auto b = as_number(c.value);
    const bool ok = a && b ? compare(*a, c.op, *b) : compare(cell, c.op, c.value);
    if (!ok) return false;
  }
  return true;
}

}  // namespace eco::eval
