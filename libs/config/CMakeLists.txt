add_library(eco_config yaml_section.cpp)
target_include_directories(eco_config PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_config PUBLIC yaml-cpp)
