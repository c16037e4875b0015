cmake_minimum_required(VERSION 3.25)
project(eco_mrtl VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

add_compile_options(-Wall -Wextra -Werror)
# GCC 12 reports -Wrestrict inside libstdc++ for `"literal" + std::string` at -O2 and above
# (GCC bug 105651, fixed in GCC 13); it is a false positive in the library, not in this code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

option(ECO_BUILD_TESTS "Build the test suite" ON)
option(ECO_BUILD_BENCHMARKS "Build the benchmarks" ON)
# The `fuzz` preset: the libraries, the services, the libFuzzer targets, the unit tests and the
# integration tests listed in tests/integration/{in_process,services}.cmake (clang, ASan, UBSan).
option(ECO_FUZZ "Build the sanitizer tree: fuzz targets and the tests that run sanitized" OFF)

# The shared data of the paper's group (NeuralMOVES weights). Default: the checkout's sibling.
set(ECO_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder holding data/neuralmoves")
get_filename_component(ECO_SHARED_DIR "${ECO_SHARED_DIR}" ABSOLUTE)
set(ECO_NEURALMOVES_DIR "${ECO_SHARED_DIR}/data/neuralmoves" CACHE PATH "NeuralMOVES data folder")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_library(SUMOCPP_LIBRARY sumocpp REQUIRED)
find_path(SUMO_INCLUDE_DIR libsumo/libsumo.h REQUIRED)
add_library(sumo::libsumo UNKNOWN IMPORTED)
set_target_properties(sumo::libsumo PROPERTIES IMPORTED_LOCATION "${SUMOCPP_LIBRARY}"
                                               INTERFACE_INCLUDE_DIRECTORIES "${SUMO_INCLUDE_DIR}")
# The same API over TraCI, for driving sumo-gui (eco-simulator --gui).
find_library(TRACICPP_LIBRARY tracicpp REQUIRED)
add_library(sumo::libtraci UNKNOWN IMPORTED)
set_target_properties(sumo::libtraci PROPERTIES IMPORTED_LOCATION "${TRACICPP_LIBRARY}"
                                                INTERFACE_INCLUDE_DIRECTORIES "${SUMO_INCLUDE_DIR}")

add_subdirectory(idl)
add_subdirectory(libs)
if(ECO_FUZZ)
  # The sanitizer tree: the fuzz targets, the services, the unit, integration and browser tests,
  # on the same ASan and UBSan libraries, so that running them sanitized costs only their own
  # compilation. Not the benchmarks.
  enable_testing()
  add_subdirectory(tests/fuzz)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(tests/sanitizers/environment.cmake)
  add_subdirectory(services)
  add_subdirectory(tests/unit)
  add_subdirectory(tests/integration)
  add_subdirectory(tests/browser)
  return()
endif()
add_subdirectory(services)

if(ECO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
