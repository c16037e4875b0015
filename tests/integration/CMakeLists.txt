# Built in the release tree and again in the sanitizer tree (the `fuzz` preset), where every test
# process and every service it starts runs under ASan and UBSan (tests/sanitizers/environment.cmake).
include(${CMAKE_CURRENT_LIST_DIR}/in_process.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/services.cmake)
