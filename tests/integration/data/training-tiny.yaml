# A training run small enough for a test: three iterations of two short episodes, small networks,
# one critic-only iteration, a checkpoint after every iteration.
run_id: tiny
method: mrtl
seed: 11
penetration: 0.2
iterations: 3
episodes_per_iteration: 2
checkpoint_every: 1
evaluation: ../../../configs/eval/default.yaml
episode:
  horizon_s: 60
reward: {speed: 1.0, co2_g: -7.57, scale: 0.01}
ppo:
  epochs: 2
  minibatch_size: 256
  learning_rate: 0.005
  actor_hidden: [16, 16]
  critic_hidden: [16, 16]
  zero_init_last_actor_layer: true
  initial_log_std: -1.0
  critic_warmup_iterations: 1
  scale_rewards: true   # so that resuming covers the reward scaler's checkpointed moments
workers:
  local: 2
  timeout_s: 10
  chunk_floats: 4000
dds:
  profiles: ../../../configs/dds/loopback.xml
  domain: 0
