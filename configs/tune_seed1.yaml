name: tune_seed1
# The default tune (configs/tune_sensitivity.yaml) with another base_seed (1): another
# search and other noise in every trial, training and held out, to show the spread of the verdict.
experiment:
  start_poses: []
  random_starts: 3
  rates: [0.0, 0.001, 0.01, 0.1, 1.0]   # the held-out test's, as in the paper
  seeds: 30
  duration: 300.0
  clamp: true
  train: {hidden: 10, seed: 0, steps: 4000}
  world: {slip_noise: 0.1, sonar_noise: 0.1}
  distractors: {count: 2, burst: 2.0, probability: 0.25}
  rule: {kind: asp}
  base_seed: 1
  record_every: 25       # held-out traces every 0.8 s (the superstition measures read them)
  chunk_seconds: 60.0
training:
  geometries:
    - {arena: corridor, corridor_width: 0.55, dead_end_depth: 0.3}
    - {arena: corridor, corridor_width: 0.9, dead_end_depth: 0.1}
    - {arena: horseshoe, corridor_width: 0.55, dead_end_depth: 0.3}
    - {arena: horseshoe, corridor_width: 0.9, dead_end_depth: 0.1}
  seeds: 1               # per geometry and start; new ones every generation
  duration: 60.0
  rate: 0.1
  contact_weight: 1.0
search:
  strategy: sep_cma_es
  population: 32
  generations: 40
  sigma: 0.2
  initial: 0.5
  search_rate: false
heldout:
  geometries:
    - {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3}
    - {arena: bay, corridor_width: 0.55, dead_end_depth: 0.1}
