# The integration tests that run SUMO inside the test process and start no service.
add_executable(episode_test ${CMAKE_CURRENT_LIST_DIR}/episode_test.cpp)
target_link_libraries(episode_test PRIVATE eco_eval GTest::gtest_main)
target_compile_definitions(episode_test PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(episode_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration ENVIRONMENT "${in_process_environment}")
