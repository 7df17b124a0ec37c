# math: portable (XLA capped at AVX; aspjax.numerics)
name: heldout
start_poses: []
random_starts: 3
rates:
- 0.0
- 0.001
- 0.01
- 0.1
- 1.0
seeds: 30
duration: 300.0
conditioned: sonar
sensitivity: table1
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
record_every: 25
block_trials: null
variants:
  named:
  - name: learned bay w=0.9 d=0.3
    sensitivity: &id001
    - - 0.0
      - 0.0
      - 0.425471
      - 0.0
      - 1.0
    - - 0.0
      - 1.0
      - 0.0
      - 0.458585
      - 1.0
    - - 0.0
      - 0.916689
      - 0.0
      - 1.0
      - 1.0
    - - 1.0
      - 0.0
      - 0.0
      - 0.0
      - 1.0
    - - 0.0
      - 0.806077
      - 0.235364
      - 0.728701
      - 1.0
    - - 0.0
      - 1.0
      - 1.0
      - 0.994108
      - 0.377909
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 0.785849
    - - 0.0
      - 1.0
      - 0.839511
      - 1.0
      - 1.0
    - - 0.0
      - 1.0
      - 1.0
      - 0.85163
      - 0.0
    - - 0.0
      - 1.0
      - 0.999431
      - 1.0
      - 1.0
    - - 0.0
      - 0.92424
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.730531
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 1.0
    - - 0.0
      - 0.0
      - 1.0
      - 0.0
      - 0.133578
    - - 0.0
      - 0.93818
      - 0.722686
      - 1.0
      - 0.230831
    world.arena: bay
    world.corridor_width: 0.9
    world.dead_end_depth: 0.3
  - name: learned bay w=0.55 d=0.1
    sensitivity: *id001
    world.arena: bay
    world.corridor_width: 0.55
    world.dead_end_depth: 0.1
  - name: table1 bay w=0.9 d=0.3
    sensitivity: table1
    world.arena: bay
    world.corridor_width: 0.9
    world.dead_end_depth: 0.3
  - name: table1 bay w=0.55 d=0.1
    sensitivity: table1
    world.arena: bay
    world.corridor_width: 0.55
    world.dead_end_depth: 0.1
  - name: uniform bay w=0.9 d=0.3
    sensitivity: uniform
    world.arena: bay
    world.corridor_width: 0.9
    world.dead_end_depth: 0.3
  - name: uniform bay w=0.55 d=0.1
    sensitivity: uniform
    world.arena: bay
    world.corridor_width: 0.55
    world.dead_end_depth: 0.1
