# the held-out study of aspjax-tune (aspjax-sweep reruns it)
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
name: heldout
variants:
  named:
  - name: learned bay w=0.9 d=0.3
    sensitivity: &id001
    - - 0.0
      - 0.0
      - 0.0
      - 0.167465
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.903847
      - 1.0
    - - 1.0
      - 0.029299
      - 1.0
      - 0.0
      - 0.87174
    - - 1.0
      - 1.0
      - 0.85407
      - 0.0
      - 0.0
    - - 0.318632
      - 0.719844
      - 0.195004
      - 1.0
      - 0.0
    - - 0.325701
      - 0.989105
      - 0.182954
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 1.0
      - 0.781995
      - 0.136684
    - - 0.0
      - 0.546653
      - 0.467585
      - 0.852328
      - 0.0
    - - 0.0
      - 0.932141
      - 0.667813
      - 1.0
      - 1.0
    - - 0.0
      - 0.567271
      - 0.293473
      - 1.0
      - 0.846387
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 0.506141
    - - 0.0
      - 0.197381
      - 0.888237
      - 0.684435
      - 0.0
    - - 0.0
      - 0.366408
      - 0.483182
      - 1.0
      - 0.167642
    - - 0.0
      - 0.409317
      - 0.159097
      - 0.516692
      - 1.0
    - - 0.0
      - 1.0
      - 0.41174
      - 0.395262
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.215316
      - 1.0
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
