add_library(eco_eval eval_config.cpp filter.cpp result_row.cpp scenario_evaluator.cpp
                     worker_pool.cpp summary.cpp dds_deployment.cpp)
target_include_directories(eco_eval PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_eval PUBLIC eco_rl eco_sumo eco_control eco_scenario eco_config eco_common)
