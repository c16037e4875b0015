add_library(eco_v2x convert.cpp)
target_include_directories(eco_v2x PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_v2x PUBLIC eco_idl eco_spat eco_control eco_sumo)
