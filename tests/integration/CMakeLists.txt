add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_end_to_end.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_end_to_end PROPERTIES LABELS integration TIMEOUT 600)

include(${CMAKE_CURRENT_LIST_DIR}/in_process.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/services.cmake)

add_test(NAME simulator_gui
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/simulator_gui.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(simulator_gui PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
add_test(NAME chaos COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/chaos.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(chaos PROPERTIES LABELS integration TIMEOUT 600)

add_test(NAME training_netns
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/training_netns.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(training_netns PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)

add_test(NAME report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report.sh ${CMAKE_BINARY_DIR})
set_tests_properties(report PROPERTIES LABELS integration TIMEOUT 120)

add_test(NAME robustness
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robustness.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(robustness PROPERTIES LABELS integration TIMEOUT 300)

# DDS Security: the keystore, the secure deployment's results, intruders and a packet capture.
add_executable(dds_probe dds_probe.cpp)
target_link_libraries(dds_probe PRIVATE eco_dds CLI11::CLI11)
add_test(NAME dds_security
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_security.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:dds_probe>)
set_tests_properties(dds_security PROPERTIES LABELS integration TIMEOUT 600)
add_test(NAME dds_security_capture
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_security_capture.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(dds_security_capture PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77)
