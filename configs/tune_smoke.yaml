# A tune in seconds (tests, a first try): one training arena, 6 candidates x 3 generations
# of 4-s trials, a held-out test of 2 starts x 2 rates x 2 seeds x 8 s.
name: tune_smoke
experiment:
  start_poses: []
  random_starts: 2
  rates: [0.0, 1.0]
  seeds: 2
  duration: 8.0
  train: {hidden: 10, seed: 0, steps: 4000}
  world: {slip_noise: 0.1, sonar_noise: 0.1}
  distractors: {count: 2}
  record_every: 25
  chunk_seconds: 4.0
training:
  geometries: [{arena: corridor, corridor_width: 0.55, dead_end_depth: 0.3}]
  duration: 4.0
  rate: 1.0
search: {population: 6, generations: 3}
heldout:
  geometries: [{arena: bay, corridor_width: 0.9, dead_end_depth: 0.3}]
