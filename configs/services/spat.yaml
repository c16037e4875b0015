# eco-spat: the roadside unit. SPaT of every signalized intersection, every tick.
dds:
  profiles: ../dds/loopback.xml
  domain: 0
impairments:               # for robustness experiments; all off by default
  delay_ticks: 0           # SPaT describes the controller as it was this many ticks ago
  drop_probability: 0.0    # share of SPaT messages never sent
  timing_noise_s: 0.0      # standard deviation added to every predicted end time
  seed: 1
