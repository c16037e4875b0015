#include "learn/ppo_config.hpp"

#include <gtest/gtest.h>

namespace eco::learn {
namespace {

void expect_error(const std::string& yaml, const std::string& fragment) {
  try {
    read_ppo_config(config::load_text(yaml, "test.yaml").section("ppo"));
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(PpoConfig, TheDefaultsFileHoldsThePapersSettings) {
  const PpoConfig c = load_ppo_config(ECO_SOURCE_DIR "/configs/training/ppo-defaults.yaml");
  EXPECT_DOUBLE_EQ(c.gamma, 0.99);
  EXPECT_DOUBLE_EQ(c.gae_lambda, 0.95);
  EXPECT_DOUBLE_EQ(c.clip_range, 0.2);
  EXPECT_EQ(c.epochs, 10);
  EXPECT_DOUBLE_EQ(c.value_coef, 0.5);
  EXPECT_DOUBLE_EQ(c.entropy_coef, 0.0);
  EXPECT_DOUBLE_EQ(c.max_grad_norm, 0.5);
  EXPECT_DOUBLE_EQ(c.adam_eps, 1e-5);
  EXPECT_DOUBLE_EQ(c.actor_learning_rate, 0.005);
  EXPECT_DOUBLE_EQ(c.critic_learning_rate, 0.005);
  EXPECT_EQ(c.learning_rate_schedule, PpoConfig::LearningRateSchedule::constant);
  EXPECT_EQ(c.actor_hidden, (std::vector<int>{128, 128, 128}));
  EXPECT_EQ(c.critic_hidden, (std::vector<int>{128, 128, 128}));
  EXPECT_TRUE(c.zero_init_last_actor_layer);
  EXPECT_EQ(c.critic_warmup_iterations, 30);
  EXPECT_EQ(c.minibatch_count, 4);
  EXPECT_EQ(c.minibatch_size, 0);
  EXPECT_EQ(c.gradient_sign, 1.0f);
}

TEST(PpoConfig, SeparateLearningRatesOverrideTheSharedOne) {
  const PpoConfig c =
      read_ppo_config(config::load_text("ppo: {learning_rate: 0.01, critic_learning_rate: 0.002, "
                                        "minibatch_size: 256}",
                                        "t.yaml")
                          .section("ppo"));
  EXPECT_DOUBLE_EQ(c.actor_learning_rate, 0.01);
  EXPECT_DOUBLE_EQ(c.critic_learning_rate, 0.002);
  EXPECT_EQ(c.minibatch_size, 256);
  EXPECT_EQ(c.minibatch_count, 0);
}

TEST(PpoConfig, RefusesUnknownKeysBadRangesAndConflicts) {
  expect_error("ppo: {gamma: 0.99, clip_rnage: 0.2}", "unknown key 'ppo.clip_rnage'");
  expect_error("ppo: {gamma: 1.5}", "ppo.gamma");
  expect_error("ppo: {epochs: 2.5}", "ppo.epochs");
  expect_error("ppo: {minibatch_count: 4, minibatch_size: 64}", "not both");
  expect_error("ppo: {actor_hidden: [128, 0]}", "ppo.actor_hidden");
  expect_error("ppo: {actor_hidden: [12.5]}", "whole numbers");
  expect_error("ppo: {adam_eps: 0}", "ppo.adam_eps");
  expect_error("ppo: {target_kl: -0.01}", "ppo.target_kl");
  expect_error("ppo: {zero_init_last_actor_layer: maybe}", "true or false");
  expect_error("ppo: {learning_rate_schedule: cosine}", "ppo.learning_rate_schedule");
}

TEST(PpoConfig, YamlTextReadsBackToTheSameConfig) {
  PpoConfig c;
  c.gamma = 0.9;
  c.clip_range = 0.1234567890123;
  c.minibatch_size = 64;
  c.minibatch_count = 0;
  c.actor_hidden = {32, 16};
  c.value_clip_range = 0.3;
  c.target_kl = 0.015;
  c.seed = 123456789;
  c.zero_init_last_actor_layer = false;
  const PpoConfig r = read_ppo_config(config::load_text(to_yaml(c), "t").section("ppo"));
  EXPECT_EQ(to_yaml(r), to_yaml(c));
  EXPECT_DOUBLE_EQ(r.clip_range, c.clip_range);
  EXPECT_EQ(r.actor_hidden, c.actor_hidden);
  EXPECT_EQ(r.seed, c.seed);
  EXPECT_DOUBLE_EQ(r.target_kl, c.target_kl);
  EXPECT_FALSE(r.zero_init_last_actor_layer);
  // The default schedule is left out of the text; a linear one reads back.
  EXPECT_EQ(to_yaml(c).find("learning_rate_schedule"), std::string::npos);
  c.learning_rate_schedule = PpoConfig::LearningRateSchedule::linear;
  const PpoConfig linear = read_ppo_config(config::load_text(to_yaml(c), "t").section("ppo"));
  EXPECT_EQ(linear.learning_rate_schedule, PpoConfig::LearningRateSchedule::linear);
  // So is a learned log-std; a fixed one reads back.
  EXPECT_EQ(to_yaml(c).find("learn_log_std"), std::string::npos);
  c.learn_log_std = false;
  EXPECT_FALSE(read_ppo_config(config::load_text(to_yaml(c), "t").section("ppo")).learn_log_std);
}

TEST(PpoConfig, ALinearScheduleFallsWithTheIterationsLeft) {
  PpoConfig c;
  c.actor_learning_rate = 0.004;
  c.critic_learning_rate = 0.002;
  const LearningRates first = learning_rates_at(c, 0, 400);
  EXPECT_DOUBLE_EQ(learning_rates_at(c, 399, 400).actor, 0.004);  // constant: the same throughout
  c.learning_rate_schedule = PpoConfig::LearningRateSchedule::linear;
  EXPECT_DOUBLE_EQ(first.actor, 0.004);
  EXPECT_DOUBLE_EQ(learning_rates_at(c, 0, 400).critic, 0.002);
  EXPECT_DOUBLE_EQ(learning_rates_at(c, 100, 400).actor, 0.003);
  EXPECT_NEAR(learning_rates_at(c, 399, 400).critic, 0.002 / 400, 1e-15);
  EXPECT_DOUBLE_EQ(learning_rates_at(c, 500, 400).actor, 0.0);  // a run continued past its end
}

}  // namespace
}  // namespace eco::learn
