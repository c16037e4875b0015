// The SUMO calls through libtraci: a sumo or sumo-gui process driven over TraCI.
// libtraci.h must come before any other SUMO header: it makes SUMO's headers declare their
// classes in namespace libtraci, and they are included once per file.
#include <libsumo/libtraci.h>

#include "sumo/sumo_api_table.hpp"

namespace eco::sumo::detail {

const SumoApi& libtraci_api() {
  return table_of<libtraci::Simulation, libtraci::Vehicle, libtraci::VehicleType,
                  libtraci::TrafficLight, libtraci::Lane>();
}

}  // namespace eco::sumo::detail
