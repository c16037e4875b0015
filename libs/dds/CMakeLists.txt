find_package(OpenSSL REQUIRED)
add_library(eco_dds participant.cpp peer_watch.cpp security.cpp enclave_check.cpp)
target_include_directories(eco_dds PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_dds PUBLIC eco_idl fastrtps fastcdr PRIVATE OpenSSL::Crypto)
