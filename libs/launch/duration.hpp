#pragma once
// Compose durations ("1s", "500ms", "1m30s", "1.5h"): the syntax of healthcheck intervals and
// stop_grace_period. Docker Compose reads them with Go's time.ParseDuration, so this accepts the
// same units (ns, us, µs, ms, s, m, h), fractions and sequences, and refuses a bare number other
// than 0 (Go does too: "5" is ambiguous, 5 s or 5 ns).
#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace eco::launch {

using Duration = std::chrono::nanoseconds;

// nullopt when `text` is not a duration; negative durations are refused (none makes sense here).
std::optional<Duration> parse_duration(std::string_view text);

// The shortest form that parse_duration reads back exactly: "1m30s", "500ms", "0s".
std::string format_duration(Duration d);

}  // namespace eco::launch
