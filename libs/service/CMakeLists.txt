add_library(eco_service runtime.cpp service_config.cpp)
target_include_directories(eco_service PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_service PUBLIC eco_config eco_dds)
