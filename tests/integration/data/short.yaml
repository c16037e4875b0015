# A short episode for tests.
episode:
  step_s: 0.5
  warmup_s: 25
  horizon_s: 300
emissions:
  fleet: ../../../configs/emissions/fleet.yaml
