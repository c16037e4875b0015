add_library(eco_training training_config.cpp task_plan.cpp rollout_runner.cpp wire.cpp
                         learner.cpp)
target_include_directories(eco_training PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_training PUBLIC eco_rl eco_learn eco_eval eco_dds eco_service eco_idl
                                          eco_common)
