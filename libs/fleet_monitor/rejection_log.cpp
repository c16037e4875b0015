#include "fleet_monitor/rejection_log.hpp"

namespace eco::fleet_monitor {

RejectionLog::RejectionLog(std::ostream* out, std::chrono::milliseconds interval)
    : out_(out), interval_(interval) {}

void RejectionLog::reject(const std::string& reason, const std::string& detail, WallTime now) {
  ++counts_[reason];
  ++total_;
  emit(reason, detail, now, true);
}

void RejectionLog::warn(const std::string& reason, const std::string& detail, WallTime now) {
  emit(reason, detail, now, false);
}

std::uint64_t RejectionLog::count(const std::string& reason) const {
  const auto it = counts_.find(reason);
  return it == counts_.end() ? 0 : it->second;
}

void RejectionLog::emit(const std::string& reason, const std::string& detail, WallTime now,
                        bool rejected) {
  Reason& r = reasons_[reason];
  ++r.since_print;
  if (r.printed && now - r.last_print < interval_) return;
  if (out_ != nullptr) {
    *out_ << "eco-emission-monitor: warning: " << (rejected ? "rejected " : "") << reason;
    if (!detail.empty()) *out_ << " (" << detail << ")";
    if (r.printed && r.since_print > 1) {
      *out_ << "; " << r.since_print << " like it since the last warning";
    }
    if (rejected) *out_ << "; " << counts_[reason] << " so far";
    *out_ << "\n";
    out_->flush();
  }
  r.printed = true;
  r.last_print = now;
  r.since_print = 0;
}

}  // namespace eco::fleet_monitor
