add_library(eco_sumo sumo_api.cpp libsumo_api.cpp libtraci_api.cpp simulation.cpp episode.cpp
  traffic_lights.cpp av_fleet.cpp policy_controller.cpp safety_monitor.cpp
  permissive_stop_bound.cpp approach_green.cpp)
target_include_directories(eco_sumo PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_sumo PUBLIC eco_metrics eco_emissions eco_scenario eco_control sumo::libsumo
  sumo::libtraci)
