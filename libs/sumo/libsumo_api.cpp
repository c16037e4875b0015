// The SUMO calls through libsumo: SUMO inside this process.
#include <libsumo/libsumo.h>

#include "sumo/sumo_api_table.hpp"

namespace eco::sumo::detail {

const SumoApi& libsumo_api() {
  static const SumoApi api =
      make_api<libsumo::Simulation, libsumo::Vehicle, libsumo::TrafficLight, libsumo::Lane>();
  return api;
}

}  // namespace eco::sumo::detail
