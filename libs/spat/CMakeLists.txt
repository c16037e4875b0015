add_library(eco_spat signal_plan.cpp spat_frame.cpp spat_history.cpp impairments.cpp)
target_include_directories(eco_spat PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_spat PUBLIC eco_common eco_config)
