add_executable(eco-spat main.cpp spat_node.cpp)
target_link_libraries(eco-spat PRIVATE eco_v2x eco_service eco_dds eco_common CLI11::CLI11)
install(TARGETS eco-spat)
