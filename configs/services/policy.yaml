# eco-policy: the vehicle's brain. One process may serve one AV (--vehicle ID, an on-board unit)
# or every AV of a simulation (the pooled case); several may serve disjoint AVs.
dds:
  profiles: ../dds/loopback.xml
  domain: 0
method: nominal          # nominal | idm (pass-through: every AV left to its driver model)
step_s: 0.5              # the simulation step the accelerations are computed for
spat_wait_ms: 40         # wait this long for the tick's SPaT before using the newest one held
max_spat_age_s: 3.0      # older SPaT (simulated time) is not glided on: the AVs drive by IDM until
                         # it returns; the lockstep may run many times faster than real time
nominal:                 # same schema as configs/eval/default.yaml's nominal section
  max_accel_m_s2: 2.6
  max_decel_m_s2: 4.5
  min_speed_m_s: 0.5
  min_arrival_speed_m_s: 6.0
  idm:
    accel_m_s2: 2.6
    decel_m_s2: 4.5
    tau_s: 0.6
    min_gap_m: 2.5
    delta: 4
