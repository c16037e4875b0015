add_subdirectory(scenarios)
add_subdirectory(emissions)
add_subdirectory(eval)
