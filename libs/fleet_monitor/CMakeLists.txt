# The emission monitor: pure trip and totals logic and its SQLite store (eco_fleet_monitor, no
# DDS), and the config and node wiring them to DDS readers and writers (eco_fleet_monitor_node).
find_package(SQLite3 REQUIRED)

add_library(
  eco_fleet_monitor
  approach.cpp
  emission_rates.cpp
  emission_store.cpp
  fleet_monitor.cpp
  fleet_totals.cpp
  live_board.cpp
  rejection_log.cpp
  sample_check.cpp
  series.cpp
  service_health.cpp
  sqlite_db.cpp
  telemetry.cpp
  tick_assembler.cpp
  trip_tracker.cpp)
target_include_directories(eco_fleet_monitor PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_fleet_monitor PUBLIC eco_emissions eco_metrics eco_config eco_common
                                               SQLite::SQLite3)

add_library(eco_fleet_monitor_node dds_convert.cpp monitor_config.cpp monitor_node.cpp
                                   profile_qos.cpp)
target_link_libraries(eco_fleet_monitor_node PUBLIC eco_fleet_monitor eco_service eco_dds)
