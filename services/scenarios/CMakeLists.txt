add_executable(eco-scenarios main.cpp)
target_link_libraries(eco-scenarios PRIVATE eco_scenario CLI11::CLI11)
install(TARGETS eco-scenarios)
