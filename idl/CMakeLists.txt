# DDS types generated from the IDL at build time by fastddsgen; nothing generated is committed.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(ECO_IDL_FILES v2x.idl control.idl sim.idl fleet.idl training.idl)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/idl)
set(generated_sources)
foreach(idl ${ECO_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  set(outputs ${generated_dir}/${stem}.h ${generated_dir}/${stem}.cxx
              ${generated_dir}/${stem}PubSubTypes.h ${generated_dir}/${stem}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${generated_dir}
    COMMAND ${FASTDDSGEN} -replace -cs -d ${generated_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${idl}
    COMMENT "fastddsgen ${idl}"
    VERBATIM)
  list(APPEND generated_sources ${generated_dir}/${stem}.cxx ${generated_dir}/${stem}PubSubTypes.cxx)
endforeach()

add_library(eco_idl ${generated_sources})
# Consumers include "idl/fleet.h"; the generated code is not ours to warn about.
target_include_directories(eco_idl SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(eco_idl PRIVATE ${generated_dir})
target_compile_options(eco_idl PRIVATE -w)
target_link_libraries(eco_idl PUBLIC fastrtps fastcdr)
