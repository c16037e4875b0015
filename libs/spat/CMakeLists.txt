add_library(eco_spat signal_plan.cpp spat_frame.cpp)
target_include_directories(eco_spat PUBLIC ${CMAKE_SOURCE_DIR}/libs)
