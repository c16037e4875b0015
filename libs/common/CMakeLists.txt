add_library(eco_common rng.cpp csv.cpp files.cpp process.cpp progress.cpp)
target_include_directories(eco_common PUBLIC ${CMAKE_SOURCE_DIR}/libs)
