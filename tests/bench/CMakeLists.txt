# Micro-benchmarks; run by hand (not registered with ctest), e.g. build/<preset>/tests/bench/emissions_bench.
find_package(benchmark REQUIRED)

add_executable(emissions_bench emissions_bench.cpp)
target_link_libraries(emissions_bench PRIVATE eco_emissions benchmark::benchmark)

add_executable(lockstep_bench lockstep_bench.cpp)
target_link_libraries(lockstep_bench PRIVATE eco_v2x eco_dds)

add_executable(learn_bench learn_bench.cpp)
target_link_libraries(learn_bench PRIVATE eco_learn benchmark::benchmark)
