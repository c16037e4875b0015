# The environment of the tests in the sanitizer tree (the `fuzz` preset: ASan and UBSan), set
# aside for what third-party libraries do, never for the project's code; empty in other trees.
#   in_process_environment  tests that run SUMO in their own process
#   fast_dds_environment    tests whose processes open DDS participants
#   services_environment    tests that start the services (SUMO and DDS both)
#   security_environment    the DDS Security tests
set(in_process_environment "")
set(fast_dds_environment "")
set(services_environment "")
set(security_environment "")
if(NOT ECO_FUZZ)
  return()
endif()
set(in_process_environment
    "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/sanitizers/lsan.supp:print_suppressions=0")
# Fast DDS 2.9 deletes the statistics readers and writers it allocates (StatisticsReaderImpl,
# StatisticsWriterImpl) through RTPSReader and RTPSWriter, types of another size: a mismatch
# inside the library, on every participant's shutdown, that ASan would otherwise abort on.
set(fast_dds_environment "ASAN_OPTIONS=new_delete_type_mismatch=0")
set(services_environment "${in_process_environment}" "${fast_dds_environment}")
# LSan takes one suppressions file: lsan.supp and the leaks of Fast DDS's authentication plugin.
set(security_suppressions ${CMAKE_SOURCE_DIR}/tests/sanitizers/lsan.supp
                          ${CMAKE_SOURCE_DIR}/tests/sanitizers/lsan-dds-security.supp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${security_suppressions})
file(WRITE ${CMAKE_BINARY_DIR}/lsan-dds-security.supp "")
foreach(f ${security_suppressions})
  file(READ ${f} lines)
  file(APPEND ${CMAKE_BINARY_DIR}/lsan-dds-security.supp "${lines}")
endforeach()
set(security_environment
    "LSAN_OPTIONS=suppressions=${CMAKE_BINARY_DIR}/lsan-dds-security.supp:print_suppressions=0"
    "${fast_dds_environment}")
