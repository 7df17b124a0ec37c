# math: portable (XLA capped at AVX; aspjax.numerics)
name: tune
experiment:
  start_poses: []
  random_starts: 20
  rates:
  - 0.0
  - 0.1
  seeds: 1
  duration: 300.0
  conditioned: sonar
  bell:
    phase_seconds: 60.0
    period: 10.0
    pressed: 3.0
  blind_after: null
  distractors:
    count: 2
    burst: 2.0
    probability: 0.25
  rule:
    kind: asp
    dissociation_rate: null
  clamp: true
  network: null
  train:
    hidden: 10
    seed: 0
    steps: 4000
    learning_rate: 0.01
    tolerance: 0.05
  networks: 5
  world:
    control_dt: 0.032
    substeps: 1
    slip_noise: 0.1
    sonar_noise: 0.1
    max_wheel_speed: 10.0
    bumper_colliders: false
    drive: kinematic
  base_seed: 0
  chunk_seconds: 60.0
  record_every: 25
  block_trials: null
training:
  geometries:
  - arena: corridor
    corridor_width: 0.55
    dead_end_depth: 0.3
  - arena: corridor
    corridor_width: 0.9
    dead_end_depth: 0.1
  - arena: horseshoe
    corridor_width: 0.55
    dead_end_depth: 0.3
  - arena: horseshoe
    corridor_width: 0.9
    dead_end_depth: 0.1
  starts: 6
  seeds: 1
  duration: 60.0
  rate: 0.1
  contact_weight: 1.0
search:
  strategy: sep_cma_es
  searches: 8
  population: 16
  generations: 40
  sigma: 0.2
  initial: 0.5
  search_rate: false
heldout:
  geometries:
  - arena: bay
    corridor_width: 0.9
    dead_end_depth: 0.3
  - arena: bay
    corridor_width: 0.55
    dead_end_depth: 0.1
