add_library(eco_metrics trip_recorder.cpp)
target_include_directories(eco_metrics PUBLIC ${CMAKE_SOURCE_DIR}/libs)
