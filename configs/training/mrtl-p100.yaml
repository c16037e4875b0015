# MRTL: the residual on the nominal controller, a = limit(a_nominal + f_θ), trained on the training
# split at 100 % AV penetration: the paper's 400 iterations, 6 episodes each (the residual acts
# only where the nominal commands, so a batch stays near 20,000 decisions on this 2-core machine).
#   eco-trainer --config configs/training/mrtl-p100.yaml --catalog out/scenarios/paper/catalog.csv
run_id: mrtl-p100
method: mrtl
seed: 20240611
penetration: 1.0
iterations: 400
episodes_per_iteration: 6
checkpoint_every: 10
snapshot_every: 80                 # policies kept for deploy/select_policy.sh (eco.sh train)
evaluation: ../eval/default.yaml   # episode step, warm-up, emissions and the nominal controller
episode:
  horizon_s: 300                   # training episodes are shorter than evaluations (1000 s)
reward:                            # r = speed · v + co2_g · e, e in g/s (the paper's w1 = -7.57)
  speed: 1.0
  co2_g: -7.57
  scale: 0.01                      # the learner sees r × scale
  credit: ego                      # its own r (docs/findings.md: ego beat the lane mean at 100 %); lane: its lane's mean
ppo_file: ppo-paper.yaml
ppo:                               # keys replacing the file's
  learning_rate_schedule: linear   # docs/findings.md: without it, worse the longer it trained
workers:
  local: 2                         # rollout worker processes started by the trainer
  timeout_s: 20                    # silent this long: presumed dead, its task reassigned
  chunk_floats: 16000
dds:
  profiles: ../dds/loopback.xml    # ../dds/udp.xml for workers on other hosts
  domain: 0
