#pragma once
// Counted, rate-limited warnings about rejected samples. A misbehaving peer may send thousands of
// bad samples a second; the monitor must keep running and stderr must stay readable, so each
// reason is printed when first seen and then at most once per interval with the count since.
#include <chrono>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>

#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

class RejectionLog {
 public:
  explicit RejectionLog(std::ostream* out,
                        std::chrono::milliseconds interval = std::chrono::seconds(5));

  // One rejected sample; `detail` (ids, values) is printed with the reason but not counted by.
  void reject(const std::string& reason, const std::string& detail, WallTime now);
  // A warning about something accepted (an unknown vehicle type, a duplicate trip), printed
  // under the same rate limit but not counted as a rejection.
  void warn(const std::string& reason, const std::string& detail, WallTime now);

  std::uint64_t total() const { return total_; }
  std::uint64_t count(const std::string& reason) const;
  const std::map<std::string, std::uint64_t>& counts() const { return counts_; }

 private:
  struct Reason {
    WallTime last_print{};
    bool printed = false;
    std::uint64_t since_print = 0;
  };
  void emit(const std::string& reason, const std::string& detail, WallTime now, bool rejected);

  std::ostream* out_;
  std::chrono::milliseconds interval_;
  std::map<std::string, Reason> reasons_;
  std::map<std::string, std::uint64_t> counts_;
  std::uint64_t total_ = 0;
};

}  // namespace eco::fleet_monitor
