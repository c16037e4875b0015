add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_end_to_end PROPERTIES LABELS integration TIMEOUT 600)

add_executable(episode_test episode_test.cpp)
target_link_libraries(episode_test PRIVATE eco_eval GTest::gtest_main)
target_compile_definitions(episode_test PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(episode_test PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60)

add_test(NAME dds_deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_deployment.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(dds_deployment PROPERTIES LABELS integration TIMEOUT 600)
