add_library(eco_scenario context.cpp suite.cpp sampling.cpp intersection.cpp routes.cpp
                         catalog.cpp generator.cpp)
target_include_directories(eco_scenario PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_scenario PUBLIC eco_common eco_config PRIVATE Threads::Threads)
