# Episode settings shared by every evaluation (and later by training rollouts).
episode:
  step_s: 0.5        # SUMO step length
  warmup_s: 25       # simulated before control and metrics start (50 steps)
  horizon_s: 1000    # measured time after the warm-up
emissions:
  fleet: ../emissions/fleet.yaml   # vehicle types → NeuralMOVES classes; relative to this file
nominal:             # the GLOSA-style nominal controller (Algorithm 1 of the paper)
  max_accel_m_s2: 2.6
  max_decel_m_s2: 4.5
  min_speed_m_s: 0.5 # below this a vehicle is queued: IDM instead of glide/keep
  idm:               # its IDM fallback: the human drivers' parameters
    accel_m_s2: 2.6
    decel_m_s2: 4.5
    tau_s: 1.0
    min_gap_m: 2.5
    delta: 4
