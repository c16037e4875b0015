# DDS domains of the tests that start DDS participants, one range each so that tests run in
# parallel never hear each other; within its range a test picks by process id, so that two
# checkouts testing on one host rarely meet. Fast DDS takes domains up to 232 (ports 7400 + 250·d).
# From domain 102 on the ports lie in Linux's ephemeral range (32768-60999), where another socket
# may hold one: Fast DDS then binds the next participant slot (+2), which the loopback profile's
# 32 initial-peer slots still reach, so discovery holds.
#   1-19 dashboard_browser    20-44 dds_security     45-69 chaos     70-79 monitor_from_start
#   80-98 dds_security_capture
#   99-139 emission_monitor_test   140-179 dds_deployment   180-199 simulator_gui
#   200-215 training          216-231 training_netns (its local run; the hosts' own namespaces use 7)
#   232 dds_delivery_test (its cases take turns)
include(sanitizers/environment.cmake)
add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(browser)
if(ECO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
