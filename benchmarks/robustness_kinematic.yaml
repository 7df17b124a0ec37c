# The robustness study's kinematic program (configs/robustness.yaml: the 18 arenas of its grid
# under the kinematic drive, padded to its most walls), cut to 1 network x 4 starts x 120 s, for
# python benchmarks/sweep_wall.py --config benchmarks/robustness_kinematic.yaml --against REV
start_poses: []
random_starts: 4
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 1
duration: 120.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
networks: 1
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 60.0
record_every: 375
variants:
  grid:
    world.arena: [corridor, horseshoe, bay]
    world.corridor_width: [0.55, 0.7, 0.9]
    world.dead_end_depth: [0.1, 0.3]
