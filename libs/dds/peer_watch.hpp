#pragma once
// Says in the log when a peer a service depends on appears or goes, from the match count of the
// endpoint that talks to it. DDS unmatches the endpoints of a participant that stops announcing
// itself within its lease duration (configs/dds/*.xml), so a dead peer shows within that bound.
#include <cstddef>
#include <string>

namespace eco::dds {

class PeerWatch {
 public:
  // `service` names the one who logs ("eco-policy"), `peer` the one watched ("the SPaT service").
  PeerWatch(std::string service, std::string peer);
  // The endpoint's current match count; logs when it changed.
  void update(std::size_t matched);
  std::size_t matched() const { return matched_; }

 private:
  std::string service_;
  std::string peer_;
  std::size_t matched_ = 0;
};

}  // namespace eco::dds
