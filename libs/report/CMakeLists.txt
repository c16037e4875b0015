add_library(eco_report format.cpp results_file.cpp statistics.cpp comparison.cpp table1.cpp residual.cpp noise_sweep.cpp
                       safety.cpp report.cpp)
target_include_directories(eco_report PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_report PUBLIC eco_common eco_config)
