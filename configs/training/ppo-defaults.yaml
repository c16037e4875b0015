# PPO hyperparameters of the MRTL residual policy (read by eco::learn::load_ppo_config).
ppo:
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  epochs: 10
  minibatch_count: 4          # or minibatch_size: N (not both)
  value_coef: 0.5
  entropy_coef: 0.0
  max_grad_norm: 0.5
  adam_eps: 1.0e-5
  learning_rate: 0.005        # shared; actor_learning_rate / critic_learning_rate override it
  learning_rate_schedule: constant   # or linear: falling with the iterations left
  normalize_advantages: true
  value_clip_range: 0         # 0: unclipped value loss
  target_kl: 0                # 0: off; else an update stops once its KL exceeds 1.5 × this
  actor_hidden: [128, 128, 128]
  critic_hidden: [128, 128, 128]
  zero_init_last_actor_layer: true   # the residual starts at exactly 0
  initial_log_std: 0.0
  critic_warmup_iterations: 30       # critic-only iterations with the actor frozen
  normalize_observations: true
  observation_clip: 10
  scale_rewards: false
  seed: 1
