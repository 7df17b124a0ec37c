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
    - - 0.233781
      - 0.0
      - 0.141009
      - 1.0
      - 1.0
    - - 0.470435
      - 0.034189
      - 0.0
      - 0.772399
      - 1.0
    - - 1.0
      - 0.0
      - 1.0
      - 0.0
      - 0.258872
    - - 0.349312
      - 1.0
      - 0.161761
      - 0.216201
      - 0.0
    - - 0.84477
      - 0.537246
      - 0.619984
      - 0.849576
      - 0.0
    - - 0.0
      - 0.908468
      - 0.609497
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.87221
      - 0.803166
      - 0.838598
    - - 0.0
      - 0.140546
      - 0.595559
      - 1.0
      - 0.288633
    - - 0.0
      - 0.716593
      - 0.965139
      - 0.320363
      - 0.255816
    - - 0.0
      - 0.397802
      - 0.983834
      - 0.993868
      - 0.069864
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.261116
      - 0.480084
      - 0.414808
      - 0.0
    - - 0.0
      - 0.990809
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.145962
      - 0.252359
      - 0.197842
      - 1.0
    - - 0.022837
      - 0.883626
      - 0.366642
      - 0.634168
      - 0.968335
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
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
