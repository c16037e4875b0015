add_library(eco_rl observation.cpp actor.cpp rollout.cpp)
target_include_directories(eco_rl PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_rl PUBLIC eco_learn eco_sumo eco_control eco_emissions)
