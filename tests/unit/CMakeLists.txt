# One executable per library; ctest sees each GoogleTest case with the label `unit`.
function(eco_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             ECO_NEURALMOVES_DIR="${ECO_NEURALMOVES_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

eco_unit_test(common_test SOURCES common_test.cpp LIBS eco_common)
eco_unit_test(config_test SOURCES config_test.cpp LIBS eco_config)
eco_unit_test(emissions_test SOURCES emissions_test.cpp LIBS eco_emissions)
eco_unit_test(scenario_test SOURCES scenario_test.cpp LIBS eco_scenario)
eco_unit_test(metrics_test SOURCES metrics_test.cpp LIBS eco_metrics)
eco_unit_test(idl_test SOURCES idl_test.cpp LIBS eco_idl)
eco_unit_test(v2x_convert_test SOURCES v2x_convert_test.cpp LIBS eco_v2x)
eco_unit_test(control_test SOURCES control_test.cpp LIBS eco_control)
eco_unit_test(fleet_monitor_test SOURCES fleet_monitor_test.cpp LIBS eco_fleet_monitor_node)
eco_unit_test(launch_test SOURCES launch_test.cpp LIBS eco_launch)
find_package(ZLIB REQUIRED)
eco_unit_test(learn_test
  SOURCES learn/adam_test.cpp learn/alloc_counter.cpp learn/gae_test.cpp
          learn/gaussian_policy_test.cpp learn/mlp_test.cpp learn/normalizer_test.cpp
          learn/policy_file_test.cpp learn/ppo_config_test.cpp learn/ppo_loss_test.cpp
          learn/ppo_trainer_test.cpp learn/rollout_batch_test.cpp
  LIBS eco_learn ZLIB::ZLIB)
eco_unit_test(rl_test SOURCES rl_test.cpp LIBS eco_rl)
eco_unit_test(sumo_simulation_test SOURCES sumo_simulation_test.cpp LIBS eco_sumo)
eco_unit_test(training_test SOURCES training_test.cpp LIBS eco_training)
eco_unit_test(dashboard_test SOURCES dashboard_test.cpp LIBS eco_dashboard)
eco_unit_test(report_test SOURCES report_test.cpp LIBS eco_report)
eco_unit_test(robustness_test SOURCES robustness_test.cpp LIBS eco_control)
eco_unit_test(eval_config_test SOURCES eval_config_test.cpp LIBS eco_eval)
eco_unit_test(spat_history_test SOURCES spat_history_test.cpp LIBS eco_spat)
# Two keystores of deploy/keystore.sh (ours and a stranger's), made at build time: ctest runs
# every case in its own process, and each would otherwise make its own.
set(dds_keystores ${CMAKE_CURRENT_BINARY_DIR}/dds_security_keystores)
add_custom_command(
  OUTPUT ${dds_keystores}/stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${dds_keystores}
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/keystore.sh create ${dds_keystores}/ours --days 3650
  COMMAND ${CMAKE_SOURCE_DIR}/deploy/keystore.sh create ${dds_keystores}/theirs --days 3650
  COMMAND ${CMAKE_COMMAND} -E touch ${dds_keystores}/stamp
  DEPENDS ${CMAKE_SOURCE_DIR}/deploy/keystore.sh
  COMMENT "DDS Security keystores for dds_security_test"
  VERBATIM)
add_custom_target(dds_security_keystores DEPENDS ${dds_keystores}/stamp)
eco_unit_test(dds_security_test SOURCES dds_security_test.cpp LIBS eco_dds)
add_dependencies(dds_security_test dds_security_keystores)
target_compile_definitions(dds_security_test PRIVATE ECO_TEST_KEYSTORES="${dds_keystores}")
