# eco-launch's library: the compose file read into plain structs, the start plan, child processes,
# health checks, prefixed logs and the supervisor loop; services/launch is only its command line.
add_library(eco_launch
  duration.cpp
  interpolation.cpp
  yaml_view.cpp
  compose_file.cpp
  plan.cpp
  environment.cpp
  restart_policy.cpp
  health.cpp
  process.cpp
  log_mux.cpp
  supervisor.cpp)
target_include_directories(eco_launch PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_launch PUBLIC eco_config yaml-cpp)
