# Which of the paper's claims survive the details it leaves open (issue 12, docs/modelling.md).
# The paper's 5 ARs x 300 s, per geometry from 5 reflex networks (training seeds 0-4, each
# trained as `train:` says; a variant's `train.hidden` trains its own five) crossed with
# 20 seeded random starts x 1 seed, over the arena family (layout x corridor width x
# dead-end depth) under each drive (kinematic and dynamic, docs/modelling.md) and, on the
# default corridor, one other unknown at a time. One compiled program per drive and bumper
# setting (four in all).
#
# Sized before it ran (issue 52), by `python configs/power_starts.py --studies`: the fewest
# trials per variant whose median 99 % pigeonhole interval is at most 20 points wide for
# the AR-0.01 and AR-1 reductions on the pilot (sweeps/paper_starts_pilot) AND whose 99 %
# interval's coverage, measured for the design on sweeps/paper_starts, lies within 2 points
# of 99 %: 5 networks x 20 starts x 1 seed (widths 7.7 / 6.5 points; coverage 99.5 / 98.5 %),
# the budget spent on units rather than on seeds (the design before: 1 network x 3 starts x
# 30 seeds, coverage 68 %). `placebo_seeds: 3` adds 3 fresh rate-0 runs per unit, so that
# each variant has one independent placebo replication of every two-arm claim with 2 seeds
# per unit and arm (aspjax/reports/placebo.py).
start_poses: []
random_starts: 20
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 1
placebo_seeds: 3
duration: 300.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
networks: 5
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
