#include "sumo/sumo_api.hpp"

#include <atomic>

#include "sumo/sumo_api_table.hpp"

namespace eco::sumo {
namespace {
std::atomic<const SumoApi*> g_api{nullptr};
}

const SumoApi& api() {
  const SumoApi* current = g_api.load();
  return current != nullptr ? *current : detail::libsumo_api();
}

void use_backend(Backend backend) {
  g_api = backend == Backend::gui ? &detail::libtraci_api() : &detail::libsumo_api();
}

}  // namespace eco::sumo
