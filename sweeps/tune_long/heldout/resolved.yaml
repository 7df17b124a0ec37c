# math: portable (XLA capped at AVX2; aspjax.numerics)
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
      - 0.482292
      - 0.0
      - 1.0
    - - 0.0
      - 1.0
      - 0.0
      - 1.0
      - 1.0
    - - 0.0
      - 1.0
      - 0.0
      - 1.0
      - 1.0
    - - 1.0
      - 1.0
      - 0.0
      - 0.0
      - 1.0
    - - 1.0
      - 1.0
      - 0.757459
      - 0.045064
      - 0.289595
    - - 1.0
      - 0.0
      - 0.157032
      - 1.0
      - 0.704915
    - - 0.0
      - 1.0
      - 0.021342
      - 1.0
      - 0.123659
    - - 0.0
      - 0.301498
      - 1.0
      - 1.0
      - 0.402478
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 0.470899
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 1.0
    - - 0.0
      - 0.0
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 0.0
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 0.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 1.0
      - 1.0
    - - 0.934938
      - 0.028055
      - 0.709913
      - 0.0
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.125081
      - 1.0
    - - 0.0
      - 1.0
      - 1.0
      - 0.0
      - 0.536504
    - - 0.0
      - 0.0
      - 0.663472
      - 0.85438
      - 0.0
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
