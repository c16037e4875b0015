#pragma once
// Compose variable interpolation, applied to every value of a compose file before it is used:
// ${VAR}, $VAR, ${VAR:-default}, ${VAR-default}, ${VAR:?message}, ${VAR?message},
// ${VAR:+replacement}, ${VAR+replacement} (defaults and replacements may nest), and $$ for a
// literal $. Anything else after a $ is an error, as in Docker Compose, so that a shell
// substitution written as "$(...)" instead of "$$(...)" fails here exactly as it fails there
// instead of running with a different meaning.
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace eco::launch {

// Where variables come from: the runner's environment in production, a map in tests.
using VariableLookup = std::function<std::optional<std::string>(const std::string&)>;

// The process environment (getenv).
VariableLookup environment_lookup();

// Bad syntax or a required variable that is missing; the message has no location, the caller
// adds the file, line and key.
class InterpolationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Interpolated {
  std::string text;
  std::vector<std::string> unset;  // variables used without a default that are not set
};

Interpolated interpolate(std::string_view text, const VariableLookup& lookup);

}  // namespace eco::launch
