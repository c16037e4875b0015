#include "sumo/approach_green.hpp"

#include <stdexcept>

#include "sumo/sumo_api.hpp"

namespace eco::sumo {

void hold_approach_green(const std::string& approach_edge) {
  const auto& lights = api().trafficlight;
  bool any = false;
  for (const auto& tls : lights.getIDList()) {
    std::string state;
    for (const auto& links : lights.getControlledLinks(tls)) {
      bool from_approach = false;
      for (const auto& link : links) {
        from_approach = from_approach || api().lane.getEdgeID(link.fromLane) == approach_edge;
      }
      state += from_approach ? 'G' : 'r';
      any = any || from_approach;
    }
    // SUMO switches the signal to a program of this one state, held until set otherwise.
    if (!state.empty()) lights.setRedYellowGreenState(tls, state);
  }
  if (!any) {
    throw std::runtime_error("signals: approach_green: no signal controls a link from edge '" +
                             approach_edge + "'");
  }
}

}  // namespace eco::sumo
