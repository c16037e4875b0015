# Episode settings shared by every evaluation (and later by training rollouts).
episode:
  step_s: 0.5        # SUMO step length
  warmup_s: 25       # simulated before control and metrics start (50 steps)
  horizon_s: 1000    # measured time after the warm-up
  # The drivers SUMO drives get the bound on a stop at a permissive line that SUMO 1.15's IDM
  # lacks (libs/sumo/permissive_stop_bound.hpp); false: SUMO's IDM as it is, whose drivers can
  # creep past a closed line.
  permissive_stop_bound: true
  # planned: the signal programs of the scenario. approach_green: the signal-free reference, the
  # studied approach's links held green and every other link red throughout
  # (libs/sumo/approach_green.hpp); what a method emits above it is what the signal costs.
  signals: planned
emissions:
  fleet: ../emissions/fleet.yaml   # vehicle types → NeuralMOVES classes; relative to this file
nominal:             # the GLOSA-style nominal controller (Algorithm 1 of the paper)
  max_accel_m_s2: 2.6
  max_decel_m_s2: 4.5
  min_speed_m_s: 0.5 # below this a vehicle is queued: IDM instead of glide/keep
  min_arrival_speed_m_s: 6.0  # a glide that would reach the stop line slower stops by IDM instead
  target_green: next # next: the signal's next green (one out of reach: IDM); reachable: the first
                     # green reachable at the current speed, from the signal's cycle
  idm_mode: driver_model  # who drives an AV in IDM mode: driver_model, SUMO's (the humans' IDM);
                          # commanded_while_moving, the idm below (Algorithm 1's v_IDM) while the
                          # AV moves at min_speed_m_s or more with no vehicle ahead on a
                          # neighbouring lane within merge_watch_m, so that MRTL's residual acts
                          # there too (docs/findings.md, Who drives in IDM mode)
  merge_watch_m: 50       # such a vehicle may have to merge in front: SUMO's driver model makes room
  idm:               # the AVs' car following while they keep speed or glide, and in IDM mode as
                     # idm_mode says: the humans' parameters but a 0.6 s time headway, a
                     # cooperative-ACC gap, which the safety layer below still bounds at a 1 s
                     # reaction (docs/findings.md, Where the CO2 goes)
    accel_m_s2: 2.6
    decel_m_s2: 4.5
    tau_s: 0.6
    min_gap_m: 2.5
    delta: 4
safety:              # counted per episode for every vehicle (eco-eval's safety columns)
  emergency_decel_m_s2: 4.5  # braking harder than this is emergency braking (SUMO's passenger
                             # car decel and the humans' IDM comfortable bound)
  safe_following:            # the AVs' safety layer under every command (control/safe_following.hpp)
    reaction_s: 1.0          # Krauss' safe speed: stop behind the leader after this reaction time
    decel_m_s2: 4.5          # if it brakes this hard; both vehicles assumed capable of it
    max_decel_m_s2: 9.0      # emergency braking, used only to keep that bound
    min_gap_m: 2.5           # left to the leader at standstill (SUMO's minGap)
# Robustness runs (Figure 4 of the paper), off here; eco-eval --set turns them on, e.g.
# --set control_noise.sigma2=0.5 or --set spat_impairments.delay_ticks=4.
# control_noise:       # added to every acceleration an AV's controller commands (in process)
#   sigma2: 0.0        # control noise N(0, sigma2), drawn afresh for every command
#   bias_mean: 0.0     # bias noise N(bias_mean, bias_variance), drawn once per vehicle
#   bias_variance: 0.0 # the paper's N(mu, 0.3): 0.3
#   seed: 1
# spat_impairments:    # the in-process SPaT join, with the keys of eco-spat's `impairments:`
#   delay_ticks: 0     # the AVs get the frame of k ticks ago
#   drop_probability: 0.0  # a lost frame leaves the previous one in place
#   timing_noise_s: 0.0
#   seed: 1
