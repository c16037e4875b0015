# libFuzzer targets (the `fuzz` preset: clang, ASan and UBSan). Each has a seed corpus made at
# build time from the project's own files, and a bounded, seeded run as a ctest test (label
# `fuzz`); `deploy/eco.sh fuzz [SECONDS]` runs each for longer.
set(ECO_FUZZ_RUNS 20000 CACHE STRING "Executions per target in the bounded ctest run")

function(eco_fuzz_target name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/${name}.found)
  # -seed fixes libFuzzer's mutations: the same executions on every run.
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:${name}> -runs=${ECO_FUZZ_RUNS} -seed=1 -timeout=10
                   -rss_limit_mb=2048 ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  file(MAKE_DIRECTORY ${scratch})
endfunction()

# Seeds: the repository's own YAML files, behind the byte that picks their loader.
set(config_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_config)
file(MAKE_DIRECTORY ${config_corpus})
foreach(pair "s;scenarios" "e;eval" "p;training" "t;training")
  list(GET pair 0 loader)
  list(GET pair 1 folder)
  file(GLOB yamls ${CMAKE_SOURCE_DIR}/configs/${folder}/*.yaml)
  foreach(yaml ${yamls})
    get_filename_component(stem ${yaml} NAME_WE)
    file(READ ${yaml} text)
    file(WRITE ${config_corpus}/${loader}-${stem}.yaml "${loader}${text}")
  endforeach()
endforeach()
eco_fuzz_target(fuzz_config SOURCES fuzz_config.cpp
                LIBS eco_scenario eco_eval eco_learn eco_training)

# Seeds: the trained policies as shipped.
set(policy_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_policy_file)
file(MAKE_DIRECTORY ${policy_corpus})
file(GLOB policies ${CMAKE_SOURCE_DIR}/configs/policies/*/policy.eco)
foreach(policy ${policies})
  get_filename_component(dir ${policy} DIRECTORY)
  get_filename_component(method ${dir} NAME)
  configure_file(${policy} ${policy_corpus}/${method}.eco COPYONLY)
endforeach()
eco_fuzz_target(fuzz_policy_file SOURCES fuzz_policy_file.cpp LIBS eco_learn)

# Seeds: one valid sample of each type, and one short episode for the monitor, from the seed
# maker.
add_executable(make_dds_seeds make_dds_seeds.cpp)
target_link_libraries(make_dds_seeds PRIVATE eco_v2x eco_spat eco_idl)
set(dds_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_dds_samples)
set(monitor_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/fuzz_monitor_samples)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dds_seeds.stamp
                   COMMAND make_dds_seeds ${dds_corpus} ${monitor_corpus}
                   COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/dds_seeds.stamp
                   DEPENDS make_dds_seeds)
add_custom_target(dds_seeds ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/dds_seeds.stamp)
eco_fuzz_target(fuzz_dds_samples SOURCES fuzz_dds_samples.cpp
                LIBS eco_v2x eco_spat eco_learn eco_training eco_idl)
eco_fuzz_target(fuzz_monitor_samples SOURCES fuzz_monitor_samples.cpp
                LIBS eco_fleet_monitor_node eco_idl)
target_compile_definitions(fuzz_monitor_samples PRIVATE ECO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# What deploy/eco.sh builds in this tree: the targets and their seeds, none of the rest.
add_custom_target(fuzz_targets DEPENDS fuzz_config fuzz_policy_file fuzz_dds_samples
                                       fuzz_monitor_samples dds_seeds)
