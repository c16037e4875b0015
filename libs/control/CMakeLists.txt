add_library(eco_control idm.cpp nominal.cpp nominal_config.cpp perception.cpp)
target_include_directories(eco_control PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_control PUBLIC eco_spat eco_config)
