# A tune in seconds (tests, a first try): two searches side by side on one training arena,
# 6 candidates x 3 generations of 4-s trials, a held-out test of 2 networks x 2 starts x
# 1 seed x 8 s.
name: tune_smoke
experiment:
  start_poses: []
  random_starts: 2
  networks: 2
  rates: [0.0, 1.0]
  seeds: 1
  duration: 8.0
  train: {hidden: 10, seed: 0, steps: 4000}
  world: {slip_noise: 0.1, sonar_noise: 0.1}
  distractors: {count: 2}
  record_every: 25
  chunk_seconds: 4.0
training:
  geometries: [{arena: corridor, corridor_width: 0.55, dead_end_depth: 0.3}]
  starts: 2
  duration: 4.0
  rate: 1.0
search: {searches: 2, population: 6, generations: 3}
heldout:
  geometries: [{arena: bay, corridor_width: 0.9, dead_end_depth: 0.3}]
