# The paper suite with the closest peer's human drivers (IntersectionZoo's sampled IDM
# parameters, their means over the 350 human vehicle types of
# ../shared/data/peer-scenarios/intersectionzoo-b21/p0.2-seed0: acceleration 0.744 m/s²,
# deceleration 1.652 m/s², headway 0.335 s, standstill gap 2.068 m) and the AVs on SUMO's
# defaults, as the peer's AV type is. Approaches, demand and signals are the paper suite's (same
# seed); penetration 0 gives each approach's all-human baseline, the IDM row of a comparison
# in which the AVs' SUMO type is not the humans'. docs/findings.md, *The baseline's drivers*.
name: paper-peer-drivers
seed: 20240611
approaches: 600
test_fraction: 0.2          # share of approaches held out as the test split
penetrations: [0, 0.2, 1.0]
demand_duration_s: 1100     # arrivals cover warm-up + horizon of the default episode

context:                    # drawn uniformly and independently per approach
  lane_length_m: {min: 75, max: 400}     # rounded to 1 m
  inflow_veh_h: {min: 675, max: 900}     # per through lane of the approach, rounded to 1 veh/h
  speed_limit_m_s: {min: 10, max: 15}    # rounded to 0.01 m/s
  lanes: {min: 1, max: 3}                # through lanes
  green_s: {min: 25, max: 30}            # whole seconds
  red_s: {min: 25, max: 30}              # whole seconds, yellow not included
  left_turn: [none, protected, unprotected]

demand:
  turn_shares: {left: 0.1, straight: 0.8, right: 0.1}
  side_inflow_veh_h: 300    # per lane on each side street

network:
  side_length_m: 150
  side_speed_limit_m_s: 13.89

signal:
  yellow_s: 3
  all_red_s: 2
  protected_left_green_s: 7
  min_side_green_s: 5

human_driver:               # IntersectionZoo's sampled human drivers, their means
  accel_m_s2: 0.744
  decel_m_s2: 1.652
  emergency_decel_m_s2: 4.5
  tau_s: 0.335
  min_gap_m: 2.068
  delta: 4
  length_m: 5.0
  speed_factor_dev: 0.1
  stepping_s: 0.25

av_driver:                  # SUMO's defaults, as the peer's AV type `rl`
  accel_m_s2: 2.6
  decel_m_s2: 4.5
  emergency_decel_m_s2: 4.5
  tau_s: 1.0
  min_gap_m: 2.5
