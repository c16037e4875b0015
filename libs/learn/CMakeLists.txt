# Learning: MLPs, the Gaussian actor and critic, Adam, PPO with GAE, observation normalisation,
# rollout batches and policy files.
find_package(ZLIB REQUIRED)
add_library(eco_learn
  adam.cpp
  gae.cpp
  gaussian_policy.cpp
  mlp.cpp
  normal.cpp
  observation_normalizer.cpp
  policy_file.cpp
  ppo_checkpoint.cpp
  ppo_config.cpp
  ppo_loss.cpp
  ppo_trainer.cpp
  reward_scaler.cpp
  rollout_batch.cpp
  running_moments.cpp)
target_include_directories(eco_learn PUBLIC ${CMAKE_SOURCE_DIR}/libs)
target_link_libraries(eco_learn PUBLIC eco_common eco_config Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
