#include "launch/duration.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <utility>

namespace eco::launch {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Nanoseconds per unit; longest names first is not needed as units are read whole.
std::optional<long double> unit_ns(std::string_view unit) {
  if (unit == "ns") return 1.0L;
  if (unit == "us" || unit == "\xC2\xB5s" || unit == "\xCE\xBCs") return 1e3L;
  if (unit == "ms") return 1e6L;
  if (unit == "s") return 1e9L;
  if (unit == "m") return 60e9L;
  if (unit == "h") return 3600e9L;
  return std::nullopt;
}

}  // namespace

std::optional<Duration> parse_duration(std::string_view text) {
  if (text == "0") return Duration{0};
  if (text.empty()) return std::nullopt;
  long double total = 0.0L;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t start = i;
    while (i < text.size() && is_digit(text[i])) ++i;
    const bool whole = i > start;
    if (i < text.size() && text[i] == '.') {
      ++i;
      const std::size_t fraction = i;
      while (i < text.size() && is_digit(text[i])) ++i;
      if (!whole && i == fraction) return std::nullopt;  // "." alone
    } else if (!whole) {
      return std::nullopt;  // a unit without a number, or a sign
    }
    double number = 0.0;
    const auto [end, ec] = std::from_chars(text.data() + start, text.data() + i, number);
    if (ec != std::errc() || end != text.data() + i) return std::nullopt;
    const std::size_t unit_start = i;
    while (i < text.size() && !is_digit(text[i]) && text[i] != '.') ++i;
    const auto ns = unit_ns(text.substr(unit_start, i - unit_start));
    if (!ns) return std::nullopt;  // missing or unknown unit
    total += static_cast<long double>(number) * *ns;
    if (total > 9.0e18L) return std::nullopt;  // would overflow 64-bit nanoseconds
  }
  return Duration(static_cast<Duration::rep>(std::llround(total)));
}

std::string format_duration(Duration d) {
  if (d.count() <= 0) return "0s";
  static constexpr std::array<std::pair<const char*, long long>, 6> kUnits{{
      {"h", 3'600'000'000'000LL},
      {"m", 60'000'000'000LL},
      {"s", 1'000'000'000LL},
      {"ms", 1'000'000LL},
      {"us", 1'000LL},
      {"ns", 1LL},
  }};
  long long rest = d.count();
  std::string out;
  for (const auto& [name, size] : kUnits) {
    if (rest >= size) {
      out += std::to_string(rest / size) + name;
      rest %= size;
    }
  }
  return out;
}

}  // namespace eco::launch
