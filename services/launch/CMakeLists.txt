add_executable(eco-launch main.cpp)
target_link_libraries(eco-launch PRIVATE eco_launch CLI11::CLI11)
install(TARGETS eco-launch)
