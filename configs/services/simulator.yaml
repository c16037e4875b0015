# eco-simulator: the world. Runs one episode in SUMO, publishes every tick over DDS, waits for the
# AVs' commands up to a deadline, applies them, and steps.
dds:
  profiles: ../dds/loopback.xml
  domain: 0
evaluation: ../eval/default.yaml   # episode timing, emission fleet and nominal parameters
deadline_ms: 200        # how long a tick waits for its commands
resend_ms: 50           # a tick unanswered this long is published again (a lost or early sample)
command_poll_us: 300    # a tick polls this long for its commands before it blocks (0: blocks at once)
fallback: idm           # idm | nominal: what drives an AV whose command is late, missing or invalid
max_accel_m_s2: 2.6     # commands outside [-max_decel, max_accel] are invalid
max_decel_m_s2: 4.5
wait_for_policy_s: 10   # at start, wait this long for the policies and monitors to subscribe (0: none)
monitor_window_ticks: 200  # run at most this many ticks ahead of the slowest emission monitor (0: no bound)
monitor_wait_ms: 2000   # how long one window waits for the monitors to catch up before going on
realtime_factor: 0      # pace to this many times real time for watching (0: as fast as possible)
scenario:               # what runs when the command line names no scenario: the README's demo
  catalog: ../../out/scenarios/smoke/catalog.csv
  id: a0001-p20         # 20 % AV penetration
