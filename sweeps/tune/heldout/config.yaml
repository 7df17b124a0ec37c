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
    - - 0.197314
      - 0.0
      - 0.0
      - 0.278152
      - 1.0
    - - 0.0
      - 0.795315
      - 0.145413
      - 0.826241
      - 1.0
    - - 0.0
      - 0.917131
      - 0.0
      - 1.0
      - 1.0
    - - 0.860225
      - 0.703979
      - 0.0
      - 0.231763
      - 1.0
    - - 0.417767
      - 0.962493
      - 0.184699
      - 0.0
      - 0.739459
    - - 0.0
      - 0.086872
      - 0.610481
      - 0.474387
      - 0.363729
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 0.712952
      - 0.38108
      - 1.0
      - 0.411612
    - - 0.0
      - 1.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.493956
      - 1.0
      - 0.0
      - 0.265787
    - - 0.0
      - 0.433807
      - 0.850921
      - 1.0
      - 0.437368
    - - 0.0
      - 0.185899
      - 0.935261
      - 0.759865
      - 0.0
    - - 0.0
      - 0.136161
      - 0.973568
      - 1.0
      - 0.876238
    - - 0.0
      - 0.0
      - 0.672149
      - 0.284494
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.288994
      - 1.0
    - - 0.0
      - 0.218258
      - 0.0
      - 0.0
      - 1.0
    - - 0.131454
      - 0.935291
      - 0.861271
      - 0.0
      - 0.377266
    - - 0.0
      - 1.0
      - 0.471556
      - 0.0
      - 0.356433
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
