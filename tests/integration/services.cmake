# The integration tests that start the services as real processes over loopback DDS: built in the
# release tree and again in the sanitizer tree (the `fuzz` preset), where every service runs under
# ASan and UBSan. Between them they start every service: the simulator, SPaT and policy services
# and `eco-eval --transport dds` (dds_deployment), the emission monitor, the launcher, and the
# trainer with its rollout workers.
set(services_environment "")
set(fast_dds_environment "")
if(ECO_FUZZ)
  # Fast DDS 2.9 deletes the statistics readers and writers it allocates (StatisticsReaderImpl,
  # StatisticsWriterImpl) through RTPSReader and RTPSWriter, types of another size: a mismatch
  # inside the library, on every participant's shutdown, that ASan would otherwise abort on.
  set(fast_dds_environment "ASAN_OPTIONS=new_delete_type_mismatch=0")
  # The script tests run SUMO too: in_process.cmake's leak suppressions (included before this).
  set(services_environment "${in_process_environment}" "${fast_dds_environment}")
endif()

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
