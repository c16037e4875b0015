add_executable(eco-simulator main.cpp simulator_node.cpp)
target_link_libraries(eco-simulator PRIVATE eco_v2x eco_eval eco_service eco_dds CLI11::CLI11)
install(TARGETS eco-simulator)
