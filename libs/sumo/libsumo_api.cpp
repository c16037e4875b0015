// The SUMO calls through libsumo: SUMO inside this process.
#include <libsumo/libsumo.h>

#include "sumo/sumo_api_table.hpp"

namespace eco::sumo::detail {

const SumoApi& libsumo_api() {
  return table_of<libsumo::Simulation, libsumo::Vehicle, libsumo::VehicleType,
                  libsumo::TrafficLight, libsumo::Lane>();
}

}  // namespace eco::sumo::detail
