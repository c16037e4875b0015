# Three approaches at one penetration: the end-to-end test's suite.
name: tiny
seed: 7
approaches: 3
penetrations: [0.2]
demand_duration_s: 400
context:
  lane_length_m: {min: 75, max: 400}
  inflow_veh_h: {min: 675, max: 900}
  speed_limit_m_s: {min: 10, max: 15}
  lanes: {min: 1, max: 3}
  green_s: {min: 25, max: 30}
  red_s: {min: 25, max: 30}
  left_turn: [none, protected, unprotected]
