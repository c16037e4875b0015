# PPO as the paper trains MRTL: actor and critic 3×128, learning rate 0.005, the last actor layer
# zero-initialised (the residual starts at exactly 0), 30 critic-only iterations first. The rest
# are the usual PPO defaults (CleanRL / SB3), except epochs and minibatches sized so that an
# iteration fits this 2-core machine (see README, "Training").
ppo:
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  epochs: 4
  minibatch_size: 4096
  value_coef: 0.5
  entropy_coef: 0.0
  max_grad_norm: 0.5
  adam_eps: 1.0e-5
  learning_rate: 0.005
  normalize_advantages: true
  value_clip_range: 0
  target_kl: 0              # off, as in the paper (no KL limit is named)
  actor_hidden: [128, 128, 128]
  critic_hidden: [128, 128, 128]
  zero_init_last_actor_layer: true
  initial_log_std: -1.0     # exploration std e^-1 ≈ 0.37 m/s² around the nominal acceleration
  critic_warmup_iterations: 30
  normalize_observations: true
  observation_clip: 10
  scale_rewards: false      # the fixed reward.scale of the run does this job
