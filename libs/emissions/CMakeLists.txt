# NeuralMOVES CO2 surrogates: loading, exact and batch evaluation, fleet mapping, driving cycles.
add_library(
  eco_emissions
  batch_evaluator.cpp
  cycle_emissions.cpp
  driving_cycle.cpp
  fleet_config.cpp
  fleet_emissions.cpp
  json_layout.cpp
  model_location.cpp
  neural_moves.cpp
  submodel.cpp
  vehicle_class.cpp)
target_include_directories(eco_emissions PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_emissions PUBLIC eco_common eco_config Eigen3::Eigen
                                           nlohmann_json::nlohmann_json)
# The weights folder compiled in as the default; ECO_NEURALMOVES_DIR in the environment overrides
# it at run time (model_location.cpp).
target_compile_definitions(eco_emissions PRIVATE
                           ECO_DEFAULT_NEURALMOVES_DIR="${ECO_NEURALMOVES_DIR}")
