#pragma once
// /metrics: the latest frame in Prometheus' text exposition format (version 0.0.4). Gauges for
// what describes the open (or last) episode, since a new episode starts them from zero again;
// counters only for what grows over the monitor's life.
#include <string>

#include "fleet_monitor/live_board.hpp"

namespace eco::dashboard {

struct StreamStats {
  std::size_t open = 0;
  std::uint64_t dropped = 0;
};

std::string metrics_text(const fleet_monitor::FramePtr& frame, const StreamStats& streams);

// A label value with \, " and newlines escaped as the format requires.
std::string escape_label(const std::string& value);

}  // namespace eco::dashboard
