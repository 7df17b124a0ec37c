# Which of the paper's claims survive the details it leaves open (issue 12, docs/modelling.md).
# The paper's sweep (5 ARs x 30 seeds x 300 s) from three seeded random starts per geometry,
# over the arena family (layout x corridor width x dead-end depth) under each drive
# (kinematic and dynamic, docs/modelling.md) and, on the default corridor, one other
# unknown at a time. One compiled program per drive and bumper setting (four in all).
start_poses: []
random_starts: 3
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 60.0
record_every: 375       # a trace sample every 12 s (the study keeps few time courses); >= 12 s trials with --duration
variants:
  grid:
    world.arena: [corridor, horseshoe, bay]
    world.corridor_width: [0.55, 0.7, 0.9]
    world.dead_end_depth: [0.1, 0.3]
    world.drive: [kinematic, dynamic]
  named:
    - {name: default}
    - {name: hidden5, train.hidden: 5}
    - {name: hidden20, train.hidden: 20}
    - {name: bumper_colliders, world.bumper_colliders: true}
    - {name: noise_off, world.slip_noise: 0.0, world.sonar_noise: 0.0}
    - {name: noise_double, world.slip_noise: 0.2, world.sonar_noise: 0.2}
    - {name: dynamic, world.drive: dynamic}
    - {name: dynamic_bumper_colliders, world.drive: dynamic, world.bumper_colliders: true}   # closest to the authors' Webots robot
