add_library(eco_control idm.cpp nominal.cpp nominal_config.cpp safe_following.cpp perception.cpp control_noise.cpp)
target_include_directories(eco_control PUBLIC ${CMAKE_SOURCE_DIR}/libs)
# eco_learn for its seeded normal sampler (the control noise).
target_link_libraries(eco_control PUBLIC eco_spat eco_config eco_learn)
