#pragma once
// Says in the log when a peer a service depends on comes up or goes, from a count of the
// endpoint that talks to it: the alive writers of a reader (a writer whose process stops is not
// alive after its liveliness lease, 2 s) or the matched readers of a writer (unmatched when
// their participant's lease, 5 s, runs out); configs/dds/*.xml sets both bounds.
#include <cstddef>
#include <string>

namespace eco::dds {

class PeerWatch {
 public:
  // `service` names the one who logs ("eco-policy"), `peer` the one watched ("the SPaT service").
  PeerWatch(std::string service, std::string peer);
  // The endpoint's current count; logs when it changed.
  void update(std::size_t matched);
  std::size_t matched() const { return matched_; }

 private:
  std::string service_;
  std::string peer_;
  std::size_t matched_ = 0;
};

}  // namespace eco::dds
