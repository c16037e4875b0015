# Episode settings shared by every evaluation (and later by training rollouts).
episode:
  step_s: 0.5        # SUMO step length
  warmup_s: 25       # simulated before control and metrics start (50 steps)
  horizon_s: 1000    # measured time after the warm-up
emissions:
  fleet: ../emissions/fleet.yaml   # vehicle types → NeuralMOVES classes; relative to this file
