# The out-of-range set: approaches whose lane length, inflow and speed limit lie beyond the
# paper's ranges (paper.yaml), each at 20 % and 100 % AV penetration, to see how the methods
# carry over to intersections no policy was trained on. Everything else as in paper.yaml.
# Its split column says `train` for every scenario (nothing is held out of a set that is never
# trained on); the report treats the whole suite as one set.
name: wide
seed: 20240612
approaches: 100
test_fraction: 0.0
penetrations: [0.2, 1.0]
demand_duration_s: 1100     # arrivals cover warm-up + horizon of the default episode

context:                    # drawn uniformly and independently per approach
  lane_length_m: {min: 400, max: 600}    # paper: 75–400
  inflow_veh_h: {min: 900, max: 1100}    # paper: 675–900
  speed_limit_m_s: {min: 15, max: 18}    # paper: 10–15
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

human_driver:               # SUMO's IDM; SUMO's defaults
  accel_m_s2: 2.6
  decel_m_s2: 4.5
  emergency_decel_m_s2: 4.5  # SUMO: 9; no harder than the evaluation's emergency limit (README)
  tau_s: 1.0
  min_gap_m: 2.5
  delta: 4
  length_m: 5.0
  speed_factor_dev: 0.1
  stepping_s: 0.25
