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
