#include "control/nominal_config.hpp"

namespace eco::control {

NominalParams read_nominal_params(const config::Section& nominal, double step_s) {
  NominalParams n;
  n.step_s = step_s;
  n.max_accel_m_s2 = nominal.number_or("max_accel_m_s2", {0.1, 10}, n.max_accel_m_s2);
  n.max_decel_m_s2 = nominal.number_or("max_decel_m_s2", {0.1, 15}, n.max_decel_m_s2);
  n.min_speed_m_s = nominal.number_or("min_speed_m_s", {0, 5}, n.min_speed_m_s);
  n.min_arrival_speed_m_s =
      nominal.number_or("min_arrival_speed_m_s", {0, 30}, n.min_arrival_speed_m_s);
  n.reachable_green =
      nominal.choice_or("target_green", {"next", "reachable"}, "next") == "reachable";
  const config::Section idm = nominal.section_or_empty("idm");
  n.idm.max_accel_m_s2 = idm.number_or("accel_m_s2", {0.1, 10}, n.idm.max_accel_m_s2);
  n.idm.comfort_decel_m_s2 = idm.number_or("decel_m_s2", {0.1, 15}, n.idm.comfort_decel_m_s2);
  n.idm.time_headway_s = idm.number_or("tau_s", {0.1, 5}, n.idm.time_headway_s);
  n.idm.min_gap_m = idm.number_or("min_gap_m", {0, 20}, n.idm.min_gap_m);
  n.idm.delta = idm.number_or("delta", {1, 10}, n.idm.delta);
  n.idm.substeps = static_cast<int>(idm.integer_or("substeps", {1, 100}, n.idm.substeps));
  idm.reject_unknown_keys();
  nominal.reject_unknown_keys();
  return n;
}

}  // namespace eco::control
