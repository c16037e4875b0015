add_executable(eco-emissions main.cpp)
target_link_libraries(eco-emissions PRIVATE eco_emissions CLI11::CLI11)
