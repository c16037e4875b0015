add_executable(eco-policy main.cpp policy_node.cpp)
target_link_libraries(eco-policy PRIVATE eco_v2x eco_service eco_dds eco_control eco_eval eco_rl CLI11::CLI11)
install(TARGETS eco-policy)
