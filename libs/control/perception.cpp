#include "control/perception.hpp"

#include <stdexcept>

namespace eco::control {

bool join_spat(Perception& p, const spat::SpatFrame& frame, int signal_group, double now_s) {
  try {
    p.signal = spat::decode_timing(frame, signal_group, now_s);
    p.cycle = spat::decode_cycle(frame, signal_group);
    return true;
  } catch (const std::out_of_range&) {
    p.signal.reset();
    p.cycle.reset();
    return false;
  }
}

}  // namespace eco::control
