# MRTL: the residual on the nominal controller, a = limit(a_nominal + f_θ), trained on the training
# split at 20 % AV penetration with the paper's configuration (400 iterations, 12 episodes each).
#   eco-trainer --config configs/training/mrtl-p20.yaml --catalog out/scenarios/paper/catalog.csv
run_id: mrtl-p20
method: mrtl
seed: 20240612                     # seed 20240611 did worse on training approaches (docs/findings.md)
penetration: 0.2
iterations: 400
episodes_per_iteration: 12
checkpoint_every: 10
snapshot_every: 80                 # policies kept for deploy/select_policy.sh (eco.sh train)
evaluation: ../eval/default.yaml   # episode step, warm-up, emissions and the nominal controller
episode:
  horizon_s: 300                   # training episodes are shorter than evaluations (1000 s)
reward:                            # r = speed · v + co2_g · e, e in g/s (the paper's w1 = -7.57)
  speed: 1.0
  co2_g: -7.57
  scale: 0.01                      # the learner sees r × scale
  credit: lane                     # each AV gets its lane's mean r (README: Training), ego: its own
ppo_file: ppo-paper.yaml
workers:
  local: 2                         # rollout worker processes started by the trainer
  timeout_s: 20                    # silent this long: presumed dead, its task reassigned
  chunk_floats: 16000
dds:
  profiles: ../dds/loopback.xml    # ../dds/udp.xml for workers on other hosts
  domain: 0
