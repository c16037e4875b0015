# Built in the release tree and again in the sanitizer tree (the `fuzz` preset), where every test
# process and every service it starts runs under ASan and UBSan (tests/sanitizers/environment.cmake).

# The integration tests that run SUMO inside the test process and start no service.
add_executable(episode_test ${CMAKE_CURRENT_LIST_DIR}/episode_test.cpp)
target_link_libraries(episode_test PRIVATE eco_eval GTest::gtest_main)
target_compile_definitions(episode_test PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(episode_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration ENVIRONMENT "${in_process_environment}")

# The integration tests that start the services as real processes, over loopback DDS or from the
# command line. Between them they start every service: the simulator, SPaT and policy services
# and `eco-eval --transport dds` (dds_deployment), the emission monitor, the launcher, the trainer
# with its rollout workers (training, on two hosts in training_netns), all of them killed and
# restarted (chaos), the secure deployment (dds_security), sumo-gui (simulator_gui), eco-report
# (report), and eco-scenarios and eco-eval from the command line (cli_end_to_end, robustness).
add_test(NAME dds_deployment COMMAND ${CMAKE_CURRENT_LIST_DIR}/dds_deployment.sh ${CMAKE_BINARY_DIR}
                                     ${CMAKE_SOURCE_DIR})
set_tests_properties(dds_deployment PROPERTIES LABELS integration TIMEOUT 600
                                               ENVIRONMENT "${services_environment}")

# The real eco-emission-monitor process on real DDS (loopback), fed by a test publisher.
add_executable(emission_monitor_test ${CMAKE_CURRENT_LIST_DIR}/emission_monitor_test.cpp)
target_link_libraries(emission_monitor_test PRIVATE eco_fleet_monitor_node PkgConfig::HTTPLIB
                                                    nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(
  emission_monitor_test PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                ECO_NEURALMOVES_DIR="${ECO_NEURALMOVES_DIR}"
                                ECO_MONITOR_EXE="$<TARGET_FILE:eco-emission-monitor>")
add_dependencies(emission_monitor_test eco-emission-monitor)
gtest_discover_tests(emission_monitor_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 60 ENVIRONMENT "${fast_dds_environment}")

# The DDS readers' delivery modes, on real DDS (loopback) within the test process.
add_executable(dds_delivery_test ${CMAKE_CURRENT_LIST_DIR}/dds_delivery_test.cpp)
target_link_libraries(dds_delivery_test PRIVATE eco_dds GTest::gtest_main)
target_compile_definitions(dds_delivery_test PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(dds_delivery_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 60 ENVIRONMENT "${fast_dds_environment}")

add_executable(launch_integration_test ${CMAKE_CURRENT_LIST_DIR}/launch_test.cpp)
target_link_libraries(launch_integration_test PRIVATE GTest::gtest_main)
target_compile_definitions(launch_integration_test PRIVATE ECO_LAUNCH="$<TARGET_FILE:eco-launch>"
                                                           ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(launch_integration_test eco-launch)
gtest_discover_tests(launch_integration_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 30 ENVIRONMENT "${fast_dds_environment}")

add_test(NAME training COMMAND ${CMAKE_CURRENT_LIST_DIR}/training.sh ${CMAKE_BINARY_DIR}
                               ${CMAKE_SOURCE_DIR})
set_tests_properties(training PROPERTIES LABELS integration TIMEOUT 300
                                         ENVIRONMENT "${services_environment}")

add_test(NAME chaos COMMAND ${CMAKE_CURRENT_LIST_DIR}/chaos.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(chaos PROPERTIES LABELS integration TIMEOUT 600 ENVIRONMENT "${services_environment}")

add_test(NAME monitor_from_start COMMAND ${CMAKE_CURRENT_LIST_DIR}/monitor_from_start.sh
                                         ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(monitor_from_start PROPERTIES LABELS integration TIMEOUT 120
                                                   ENVIRONMENT "${services_environment}")

add_test(NAME cli_end_to_end COMMAND ${CMAKE_CURRENT_LIST_DIR}/cli_end_to_end.sh ${CMAKE_BINARY_DIR}
                                     ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_end_to_end PROPERTIES LABELS integration TIMEOUT 600
                                               ENVIRONMENT "${services_environment}")

add_test(NAME robustness COMMAND ${CMAKE_CURRENT_LIST_DIR}/robustness.sh ${CMAKE_BINARY_DIR}
                                 ${CMAKE_SOURCE_DIR})
set_tests_properties(robustness PROPERTIES LABELS integration TIMEOUT 300
                                           ENVIRONMENT "${services_environment}")

# DDS Security: the keystore, the secure deployment's results, intruders and a packet capture.
add_executable(dds_probe ${CMAKE_CURRENT_LIST_DIR}/dds_probe.cpp)
target_link_libraries(dds_probe PRIVATE eco_dds CLI11::CLI11)
add_test(NAME dds_security
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/dds_security.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:dds_probe>)
set_tests_properties(dds_security PROPERTIES LABELS integration TIMEOUT 600
                                              ENVIRONMENT "${security_environment}")
add_test(NAME dds_security_capture
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/dds_security_capture.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(dds_security_capture PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77
                                                      ENVIRONMENT "${security_environment}")

add_test(NAME simulator_gui
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/simulator_gui.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(simulator_gui PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77
                         ENVIRONMENT "${services_environment}")

add_test(NAME training_netns
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/training_netns.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(training_netns PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77
                         ENVIRONMENT "${services_environment}")

add_test(NAME report COMMAND ${CMAKE_CURRENT_LIST_DIR}/report.sh ${CMAKE_BINARY_DIR})
set_tests_properties(report PROPERTIES LABELS integration TIMEOUT 120 ENVIRONMENT "${services_environment}")

add_test(NAME all_human_baseline COMMAND ${CMAKE_CURRENT_LIST_DIR}/all_human_baseline.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(all_human_baseline PROPERTIES LABELS integration TIMEOUT 120
                                                   ENVIRONMENT "${services_environment}")

add_test(NAME peer_case COMMAND ${CMAKE_CURRENT_LIST_DIR}/peer_case.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(peer_case PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77
                                          ENVIRONMENT "${services_environment}")

add_test(NAME score_candidates COMMAND ${CMAKE_CURRENT_LIST_DIR}/score_candidates.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(score_candidates PROPERTIES LABELS integration TIMEOUT 60)
