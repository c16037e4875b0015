# Libraries in dependency order; services are thin shells over them.
add_subdirectory(common)
add_subdirectory(config)
add_subdirectory(emissions)
add_subdirectory(scenario)
add_subdirectory(metrics)
add_subdirectory(sumo)
add_subdirectory(eval)
