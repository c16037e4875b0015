#include "rollout_bench.hpp"

#include <chrono>
#include <cstdio>

#include "learn/policy_file.hpp"
#include "learn/ppo_trainer.hpp"
#include "rl/observation.hpp"
#include "training/rollout_runner.hpp"

namespace eco::trainer_service {

int run_rollout_bench(const training::TrainingConfig& config, const BenchOptions& o) {
  eval::EvalConfig evaluation = config.evaluation;
  evaluation.timing.horizon_s = o.horizon_s;
  const sumo::EpisodeTiming& timing = evaluation.timing;
  training::RolloutRunner runner(evaluation, config.reward, config.ppo.gamma, o.av_type);
  learn::PpoConfig ppo = config.ppo;
  // An untrained actor of the configured size costs what a trained one does; a non-zero last
  // layer keeps MRTL's residual from being a constant zero.
  ppo.zero_init_last_actor_layer = false;
  const rl::Actor actor =
      o.policy.empty()
          ? rl::Actor(config.kind, learn::make_actor(ppo, rl::kObservationSize, 1),
                      learn::ObservationNormalizer(rl::kObservationSize), config.evaluation.nominal)
          : rl::Actor::from_bundle(learn::load_policy_file(o.policy), config.evaluation.nominal);
  std::printf("rollout bench: %s, actor %d inputs, hidden", o.net.filename().c_str(),
              rl::kObservationSize);
  for (int h : ppo.actor_hidden) std::printf(" %d", h);
  std::printf(", %d episodes of %.0f s + %.0f s warm-up\n", o.episodes, timing.horizon_s,
              timing.warmup_s);
  double wall = 0.0;
  long steps = 0, decisions = 0, updates = 0, samples = 0;
  for (int e = 0; e < o.episodes; ++e) {
    training::TaskSpec task;
    task.task_id = static_cast<std::uint32_t>(e);
    task.scenario_id = o.net.stem().string();
    task.net_file = o.net;
    task.route_file = o.routes;
    task.sumo_seed = e + 1;
    task.sampler_seed = static_cast<std::uint64_t>(e + 1);
    const auto start = std::chrono::steady_clock::now();
    const auto out = runner.run(task, actor);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("  episode %d: %.2f s wall, %ld steps, %ld AV decisions, %zu samples\n", e, s,
                out.episode.steps, out.decisions, out.batch.step_count());
    wall += s;
    steps += out.episode.steps;
    decisions += out.decisions;
    updates += out.episode.vehicle_updates;
    samples += static_cast<long>(out.batch.step_count());
  }
  std::printf(
      "env steps/s %.0f  AV decisions/s %.0f  vehicle-updates/s %.0f  (%ld samples, "
      "%.2f s per episode incl. load)\n",
      steps / wall, decisions / wall, updates / wall, samples, wall / o.episodes);
  return 0;
}

}  // namespace eco::trainer_service
