// Cost of the learning hot paths at the paper's network size (3 x 128 tanh, ~30 inputs): the
// actor's deterministic action for one observation, as the policy service computes it every
// step, and one PPO update (GAE, 10 epochs of minibatch steps of actor and critic).
#include <benchmark/benchmark.h>

#include "learn/normal.hpp"
#include "learn/ppo_trainer.hpp"

namespace {

namespace learn = eco::learn;

constexpr int kObservations = 30;

void BM_ActorForwardOne(benchmark::State& state) {
  learn::PpoConfig config;
  config.zero_init_last_actor_layer = false;  // the timing must not depend on zeros
  const learn::GaussianPolicy actor = learn::make_actor(config, kObservations, 1);
  learn::MlpWorkspace ws = actor.mean_net().make_workspace();
  learn::NormalSampler normal(1);
  Eigen::VectorXf obs(kObservations);
  for (float& x : obs) x = static_cast<float>(normal.next());
  for (auto _ : state) {
    benchmark::DoNotOptimize(actor.mean(obs, ws).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ActorForwardOne);

// A batch of `samples` steps in segments of 128, with log-probs from the actor itself so the
// ratios start at 1 as in training.
learn::RolloutBatch synthetic_batch(const learn::GaussianPolicy& actor, int samples) {
  learn::RolloutBatch batch;
  batch.observation_size = kObservations;
  batch.action_size = 1;
  learn::MlpWorkspace ws = actor.mean_net().make_workspace();
  learn::NormalSampler normal(2);
  Eigen::VectorXf obs(kObservations), action(1);
  for (int i = 0; i < samples; ++i) {
    for (float& x : obs) x = static_cast<float>(normal.next());
    float log_prob = 0;
    actor.sample(obs, ws, normal, action, log_prob);
    batch.add_step({obs.data(), kObservations}, {action.data(), 1}, log_prob,
                   static_cast<float>(normal.next()));
    if ((i + 1) % 128 == 0 || i + 1 == samples) {
      batch.end_segment(learn::SegmentEnd::truncated, {obs.data(), kObservations});
    }
  }
  return batch;
}

// Arguments: batch size, minibatch count. Counters: batch and minibatch sizes, and the time
// per sample per epoch (time_per_sample_epoch, seconds with an SI prefix).
void BM_PpoUpdate(benchmark::State& state) {
  learn::PpoConfig config;  // 3 x 128 actor and critic, 10 epochs
  config.critic_warmup_iterations = 0;
  config.minibatch_count = static_cast<int>(state.range(1));
  learn::PpoTrainer trainer(config, kObservations, 1);
  const auto samples = static_cast<int>(state.range(0));
  const learn::RolloutBatch batch = synthetic_batch(trainer.actor(), samples);
  for (auto _ : state) {
    const learn::PpoStats stats = trainer.update(batch);
    benchmark::DoNotOptimize(stats.policy_loss);
  }
  state.counters["batch"] = static_cast<double>(samples);
  state.counters["minibatch"] = static_cast<double>(samples / config.minibatch_count);
  state.counters["time_per_sample_epoch"] = benchmark::Counter(
      static_cast<double>(samples) * config.epochs,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PpoUpdate)->Args({4096, 4})->Args({4096, 16})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
