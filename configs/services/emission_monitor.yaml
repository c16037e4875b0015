# eco-emission-monitor: the fleet emission view of the DDS deployment (see README, "Emission
# monitor"). Every key is optional; the values below are the defaults.

dds:
  profiles: ../dds/loopback.xml
  domain: 0

# Key of this monitor's eco/fleet/emission_report instance: give each monitor its own.
monitor_id: emission-monitor

# Vehicle types → NeuralMOVES classes and the weather; relative to this file.
fleet_config: ../emissions/fleet.yaml

window_s: 60            # [1, 86400] simulated seconds per totals window
report_period_s: 1      # [0.1, 60] wall seconds between reports and summary lines
silence_timeout_s: 10   # [0.5, 3600] wall seconds without data before open trips close as partial

# The SQLite database; relative to the working directory. --db overrides it.
db_path: out/emission_monitor.sqlite
# normal: a commit survives the monitor being killed, not a power loss; full: fsync every commit.
sqlite_synchronous: normal

# The live dashboard (README, "Dashboard"): the page, JSON endpoints, a live event stream and
# Prometheus /metrics over HTTP. --http-port overrides the port (and enables it).
http:
  enabled: true
  bind: 127.0.0.1     # an address literal; 0.0.0.0 or :: serves every interface
  port: 8787          # [0, 65535]; 0: any free port (the address is printed on stderr)
  max_streams: 8      # [1, 64] live streams (browser tabs) at once; more get 503
  # An eco-eval result CSV (relative to this file) whose idm rows give the reference line of
  # their scenario; leave it out when there is none.
  # idm_baseline: ../../out/results/smoke-idm.csv
