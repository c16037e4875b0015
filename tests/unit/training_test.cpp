// The trainer's bookkeeping without processes: which episodes an iteration draws, how
// transitions travel in chunks and are refused when they do not fit, and what a checkpoint
// resumes.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "common/files.hpp"
#include "config/yaml_section.hpp"
#include "learn/policy_file.hpp"
#include "rl/observation.hpp"
#include "test_support.hpp"
#include "training/learner.hpp"
#include "training/task_plan.hpp"
#include "training/training_config.hpp"
#include "training/wire.hpp"

namespace eco {
namespace {

std::vector<scenario::ScenarioEntry> catalog() {
  std::vector<scenario::ScenarioEntry> out;
  for (int i = 0; i < 20; ++i) {
    for (double p : {0.2, 1.0}) {
      scenario::ScenarioEntry e;
      e.context.id = "a" + std::to_string(i);
      e.penetration = p;
      e.scenario_id = scenario::scenario_id(e.context.id, p);
      e.split = i % 5 == 0 ? "test" : "train";
      e.net_file = "/n/" + e.context.id + ".net.xml";
      e.route_file = "/r/" + e.scenario_id + ".rou.xml";
      out.push_back(e);
    }
  }
  return out;
}

TEST(Checkpoint, ResumesOnlyOnTheNominalControllerItWasTrainedOn) {
  const auto config = training::load_training_config(std::filesystem::path(ECO_SOURCE_DIR) /
                                                     "configs/training/mrtl-p20.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "eco_training_test_checkpoint";
  std::filesystem::remove_all(dir);
  training::Learner(config).save_checkpoint(dir);
  EXPECT_NO_THROW(training::Learner(config).load_checkpoint(dir));
  auto changed = config;
  changed.evaluation.nominal.idm.time_headway_s = 0.8;
  try {
    training::Learner(changed).load_checkpoint(dir);
    FAIL() << "resumed on another nominal controller";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another nominal controller (idm.tau_s: 0.6, here 0.8)"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// mrtl-p20.yaml with its paths absolute and `ppo_file:` followed by `ppo_lines`, written where
// the test can load it.
std::filesystem::path run_config(const std::string& name, const std::string& ppo_lines) {
  const std::filesystem::path source(ECO_SOURCE_DIR "/configs/training");
  std::string text = read_text_file(source / "mrtl-p20.yaml");
  const auto absolute = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  absolute("evaluation: ../eval/default.yaml",
           "evaluation: " ECO_SOURCE_DIR "/configs/eval/default.yaml");
  absolute("profiles: ../dds/", "profiles: " ECO_SOURCE_DIR "/configs/dds/");
  absolute("ppo_file: ppo-paper.yaml",
           "ppo_file: " ECO_SOURCE_DIR "/configs/training/ppo-paper.yaml\n" + ppo_lines);
  const auto file = std::filesystem::temp_directory_path() / name;
  write_file_atomically(file, text);
  return file;
}

TEST(TrainingConfig, ARunsOwnPpoKeysReplaceThoseOfItsPpoFile) {
  const auto file = run_config("eco_training_test_over.yaml",
                               "ppo:\n  learning_rate_schedule: linear\n  minibatch_count: 8\n");
  const auto c = training::load_training_config(file);
  EXPECT_EQ(c.ppo.learning_rate_schedule, learn::PpoConfig::LearningRateSchedule::linear);
  EXPECT_EQ(c.ppo.minibatch_count, 8);  // the file's minibatch_size: 4096 gives way
  EXPECT_EQ(c.ppo.minibatch_size, 0);
  EXPECT_DOUBLE_EQ(c.ppo.actor_learning_rate, 0.005);  // the file's
  EXPECT_EQ(c.ppo.critic_warmup_iterations, 30);
  std::filesystem::remove(file);

  const auto bad = run_config("eco_training_test_bad_over.yaml", "ppo:\n  gamma: 2\n");
  const std::string what =
      test::error_of<config::ConfigError>([&] { training::load_training_config(bad); });
  EXPECT_NE(what.find("ppo.gamma"), std::string::npos) << what;
  EXPECT_NE(what.find("eco_training_test_bad_over.yaml"), std::string::npos) << what;
  std::filesystem::remove(bad);
}

TEST(TrainingConfig, AnInitialPolicyIsFoundFromTheConfigsFolder) {
  const auto file = run_config("eco_training_test_initial.yaml", "initial_policy: runs/a.eco\n");
  EXPECT_EQ(training::load_training_config(file).initial_policy,
            file.parent_path() / "runs" / "a.eco");
  std::filesystem::remove(file);
  const auto plain = run_config("eco_training_test_no_initial.yaml", "");
  EXPECT_TRUE(training::load_training_config(plain).initial_policy.empty());
  std::filesystem::remove(plain);
}

TEST(TrainingConfig, TheRewardCreditIsEgoLaneOrPlatoon) {
  const auto file = run_config("eco_training_test_credit.yaml", "");
  const std::string text = read_text_file(file);
  const auto with_credit = [&](const std::string& credit) {
    std::string changed = text;
    const auto at = changed.find("credit: lane");
    EXPECT_NE(at, std::string::npos);
    changed.replace(at, 12, "credit: " + credit);
    write_file_atomically(file, changed);
    return file;
  };
  EXPECT_EQ(training::load_training_config(with_credit("platoon")).reward.credit,
            rl::RewardCredit::platoon);
  EXPECT_EQ(training::load_training_config(with_credit("lane")).reward.credit,
            rl::RewardCredit::lane);
  EXPECT_EQ(training::load_training_config(with_credit("ego")).reward.credit,
            rl::RewardCredit::ego);
  const std::string what = test::error_of<config::ConfigError>(
      [&] { training::load_training_config(with_credit("fleet")); });
  EXPECT_NE(what.find("reward.credit"), std::string::npos) << what;
  EXPECT_NE(what.find("platoon"), std::string::npos) << what;
  std::filesystem::remove(file);
}

TEST(TrainingConfig, TheTimeCostIsOffUnlessGivenAndNotNegative) {
  const auto plain = run_config("eco_training_test_no_time.yaml", "");
  EXPECT_EQ(training::load_training_config(plain).reward.time_cost, 0.0);
  std::filesystem::remove(plain);
  const auto with_cost = [](const std::string& value) {
    const auto file = run_config("eco_training_test_time.yaml", "");
    std::string text = read_text_file(file);
    const auto at = text.find("  scale: 0.01");
    EXPECT_NE(at, std::string::npos);
    text.insert(at, "  time_cost: " + value + "\n");
    write_file_atomically(file, text);
    return file;
  };
  EXPECT_EQ(training::load_training_config(with_cost("13.9")).reward.time_cost, 13.9);
  const std::string what =
      test::error_of<config::ConfigError>([&] { training::load_training_config(with_cost("-1")); });
  EXPECT_NE(what.find("reward.time_cost"), std::string::npos) << what;
  std::filesystem::remove(std::filesystem::temp_directory_path() / "eco_training_test_time.yaml");
}

TEST(TaskPlan, DrawsOnlyTrainingScenariosOfItsPenetrationDeterministically) {
  const training::TaskPlan plan(catalog(), 0.2, 42, 6);
  EXPECT_EQ(plan.scenario_count(), 16u);
  const auto a = plan.iteration(3);
  const auto b = training::TaskPlan(catalog(), 0.2, 42, 6).iteration(3);
  ASSERT_EQ(a.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].scenario_id, b[i].scenario_id);
    EXPECT_EQ(a[i].sumo_seed, b[i].sumo_seed);
    EXPECT_EQ(a[i].sampler_seed, b[i].sampler_seed);
    EXPECT_EQ(a[i].task_id, 3u * 6u + i);
    EXPECT_EQ(a[i].version, 3u);
    EXPECT_NE(a[i].scenario_id.find("-p20"), std::string::npos);
    const int index = std::stoi(a[i].scenario_id.substr(1));
    EXPECT_NE(index % 5, 0) << a[i].scenario_id << " is a test scenario";
  }
  // Other iterations and seeds draw differently.
  EXPECT_NE(plan.iteration(4)[0].sampler_seed, a[0].sampler_seed);
  EXPECT_THROW(training::TaskPlan(catalog(), 0.5, 1, 1), std::runtime_error);
}

training::TaskResult result(std::size_t steps) {
  training::TaskResult r;
  r.task_id = 9;
  r.version = 2;
  r.worker_id = "w";
  r.batch.observation_size = rl::kObservationSize;
  r.batch.action_size = 1;
  std::vector<float> obs(rl::kObservationSize);
  for (std::size_t k = 0; k < steps; ++k) {
    for (int i = 0; i < rl::kObservationSize; ++i) obs[static_cast<std::size_t>(i)] = k + 0.01F * i;
    const float a = 0.1F * k;
    r.batch.add_step(obs, {&a, 1}, -0.5F, 3.0F + k);
    if (k % 7 == 6) r.batch.end_segment(learn::SegmentEnd::terminal, obs);
  }
  r.batch.end_segment(learn::SegmentEnd::truncated, obs);
  r.summary = {123.0, 9.5, 700.0, 800, 150, 1.5};
  return r;
}

TEST(Learner, ALinearLearningRateScheduleSlowsTheLaterUpdates) {
  // Two runs of 2 iterations on the same batches, one with the linear schedule: the first
  // update (the full rate in both) is the same, the second (half the rate) is not.
  auto config = training::load_training_config(std::filesystem::path(ECO_SOURCE_DIR) /
                                               "configs/training/mrtl-p20.yaml");
  config.iterations = 2;
  config.ppo.critic_warmup_iterations = 0;
  training::Learner constant(config);
  config.ppo.learning_rate_schedule = learn::PpoConfig::LearningRateSchedule::linear;
  training::Learner linear(config);
  const std::vector<training::TaskResult> batch = {result(40)};
  const auto params = [](const training::Learner& l) {
    const auto p = l.policy(true);
    Eigen::VectorXf all(p.actor.parameters().size() + p.critic->parameters().size());
    all << p.actor.parameters(), p.critic->parameters();
    return all;
  };
  const Eigen::VectorXf start = params(constant);
  constant.update(batch, 0.0);
  linear.update(batch, 0.0);
  EXPECT_NE(params(constant), start);
  EXPECT_EQ(params(constant), params(linear));
  constant.update(batch, 0.0);
  linear.update(batch, 0.0);
  EXPECT_NE(params(constant), params(linear));
}

TEST(Learner, StartsFromItsInitialPolicyAndRefusesOneThatDoesNotFitTheRun) {
  const std::filesystem::path shipped(ECO_SOURCE_DIR "/configs/policies/mrtl-p100/policy.eco");
  auto config = training::load_training_config(std::filesystem::path(ECO_SOURCE_DIR) /
                                               "configs/training/mrtl-p20.yaml");
  const learn::PolicyBundle fresh = training::Learner(config).policy();
  config.initial_policy = shipped;
  const learn::PolicyBundle file = learn::load_policy_file(shipped);
  const learn::PolicyBundle started = training::Learner(config).policy(true);
  EXPECT_NE(fresh.actor.parameters(), file.actor.parameters());
  EXPECT_EQ(started.actor.parameters(), file.actor.parameters());  // log-std included
  EXPECT_EQ(started.normalizer.moments().count(), file.normalizer.moments().count());
  EXPECT_EQ(started.normalizer.moments().mean(), file.normalizer.moments().mean());
  EXPECT_EQ(started.policy_version, 0);     // this run's iterations count from it
  EXPECT_TRUE(started.critic.has_value());  // a fresh one: the shipped file has none

  const auto refusal = [](const training::TrainingConfig& c) {
    return test::error_of<std::runtime_error>([&] { training::Learner{c}; });
  };
  auto mtl = config;
  mtl.initial_policy = ECO_SOURCE_DIR "/configs/policies/mtl-p20/policy.eco";
  EXPECT_NE(refusal(mtl).find("a mtl policy, the config trains mrtl"), std::string::npos)
      << refusal(mtl);
  auto narrow = config;
  narrow.ppo.actor_hidden = {64, 64};
  const std::string shape =
      "ppo.actor_hidden makes " + std::to_string(rl::kObservationSize) + "x64x64x1";
  EXPECT_NE(refusal(narrow).find(shape), std::string::npos) << refusal(narrow);
  auto other_nominal = config;
  other_nominal.evaluation.nominal.idm.time_headway_s = 0.8;
  EXPECT_NE(refusal(other_nominal).find("another nominal controller (idm.tau_s: 0.6, here 0.8)"),
            std::string::npos)
      << refusal(other_nominal);
  auto raw = config;
  raw.ppo.normalize_observations = false;
  EXPECT_NE(refusal(raw).find("ppo.normalize_observations"), std::string::npos) << refusal(raw);

  const auto truncated = std::filesystem::temp_directory_path() / "eco_training_test_half.eco";
  const std::string bytes = read_text_file(shipped);
  write_file_atomically(truncated, bytes.substr(0, bytes.size() / 2));
  auto broken = config;
  broken.initial_policy = truncated;
  const std::string what = refusal(broken);
  EXPECT_EQ(what.rfind("initial_policy: ", 0), 0u) << what;
  EXPECT_NE(what.find(truncated.string()), std::string::npos) << what;
  std::filesystem::remove(truncated);
}

TEST(Wire, TransitionsSurviveChunkingInAnyOrder) {
  const auto sent = result(40);
  auto chunks = training::chunk_messages("run", sent, 1000);
  ASSERT_GT(chunks.size(), 1u);
  std::reverse(chunks.begin(), chunks.end());
  training::ChunkAssembler assembler("run");
  std::optional<training::TaskResult> got;
  for (const auto& c : chunks) {
    EXPECT_FALSE(got.has_value());
    got = assembler.add(c, 2);
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->task_id, 9u);
  EXPECT_EQ(got->batch.observations, sent.batch.observations);
  EXPECT_EQ(got->batch.rewards, sent.batch.rewards);
  EXPECT_EQ(got->batch.segments.size(), sent.batch.segments.size());
  EXPECT_EQ(got->summary.env_steps, 800u);
  EXPECT_DOUBLE_EQ(got->summary.co2_g_per_vehicle, 123.0);
}

TEST(Wire, RefusesOtherRunsStaleVersionsAndBrokenChunks) {
  auto chunks = training::chunk_messages("run", result(10), 100);
  training::ChunkAssembler assembler("run");
  EXPECT_THROW(assembler.add(chunks[0], 3), training::WireError);  // stale version
  training::ChunkAssembler other("another-run");
  EXPECT_THROW(other.add(chunks[0], 2), training::WireError);
  auto bad = chunks[0];
  bad.chunk(bad.chunk_count());
  EXPECT_THROW(assembler.add(bad, 2), training::WireError);
  // A corrupted payload is refused when the task completes, with the task named.
  auto corrupt = training::chunk_messages("run", result(3), 100000);
  ASSERT_EQ(corrupt.size(), 1u);
  corrupt[0].data()[2] = 1e9F;  // observation size
  try {
    assembler.add(corrupt[0], 2);
    FAIL() << "a corrupt batch was accepted";
  } catch (const training::WireError& e) {
    EXPECT_NE(std::string(e.what()).find("task 9"), std::string::npos) << e.what();
  }
  // Partial chunks of a dead worker are forgotten: its restart starts the set again.
  EXPECT_FALSE(assembler.add(chunks[0], 2).has_value());
  assembler.drop(9, "w");
  for (std::size_t k = 1; k < chunks.size(); ++k) EXPECT_FALSE(assembler.add(chunks[k], 2));
  EXPECT_TRUE(assembler.add(chunks[0], 2).has_value());
}

}  // namespace
}  // namespace eco
