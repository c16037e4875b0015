add_executable(eco-emission-monitor main.cpp)
target_link_libraries(eco-emission-monitor PRIVATE eco_fleet_monitor_node eco_dashboard CLI11::CLI11)
