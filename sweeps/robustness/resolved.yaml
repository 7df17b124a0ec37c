# math: portable (XLA capped at AVX; aspjax.numerics)
name: robustness
start_poses: []
random_starts: 20
rates:
- 0.0
- 0.001
- 0.01
- 0.1
- 1.0
seeds: 1
placebo_seeds: 3
duration: 300.0
conditioned: sonar
sensitivity: table1
bell:
  phase_seconds: 60.0
  period: 10.0
  pressed: 3.0
blind_after: null
distractors:
  count: 0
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
  arena: corridor
  corridor_width: null
  dead_end_depth: null
  control_dt: 0.032
  substeps: 1
  slip_noise: 0.1
  sonar_noise: 0.1
  max_wheel_speed: 10.0
  bumper_colliders: false
  drive: kinematic
base_seed: 0
chunk_seconds: 60.0
record_every: 375
block_trials: null
variants:
  grid:
    world.arena:
    - corridor
    - horseshoe
    - bay
    world.corridor_width:
    - 0.55
    - 0.7
    - 0.9
    world.dead_end_depth:
    - 0.1
    - 0.3
    world.drive:
    - kinematic
    - dynamic
  named:
  - name: default
  - name: hidden5
    train.hidden: 5
  - name: hidden20
    train.hidden: 20
  - name: bumper_colliders
    world.bumper_colliders: true
  - name: noise_off
    world.slip_noise: 0.0
    world.sonar_noise: 0.0
  - name: noise_double
    world.slip_noise: 0.2
    world.sonar_noise: 0.2
  - name: dynamic
    world.drive: dynamic
  - name: dynamic_bumper_colliders
    world.drive: dynamic
    world.bumper_colliders: true
