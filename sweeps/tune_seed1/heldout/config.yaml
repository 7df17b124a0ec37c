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
base_seed: 1
chunk_seconds: 60.0
record_every: 25
block_trials: null
name: heldout
variants:
  named:
  - name: learned bay w=0.9 d=0.3
    sensitivity: &id001
    - - 0.953868
      - 0.894602
      - 0.044225
      - 0.451811
      - 0.369238
    - - 0.299319
      - 0.0
      - 0.539589
      - 0.058574
      - 1.0
    - - 1.0
      - 0.624636
      - 0.042537
      - 0.362018
      - 1.0
    - - 0.932048
      - 0.301626
      - 0.285155
      - 1.0
      - 1.0
    - - 0.0
      - 0.954356
      - 0.381439
      - 1.0
      - 0.896162
    - - 0.771467
      - 0.510765
      - 0.066459
      - 0.508581
      - 1.0
    - - 0.17454
      - 1.0
      - 1.0
      - 0.500299
      - 1.0
    - - 0.373598
      - 0.413168
      - 0.19715
      - 0.063761
      - 0.355547
    - - 0.969901
      - 0.670618
      - 0.987053
      - 0.0
      - 0.307167
    - - 0.547962
      - 1.0
      - 0.331802
      - 0.10205
      - 0.0
    - - 0.885194
      - 0.049779
      - 0.698531
      - 0.929478
      - 0.279334
    - - 0.813932
      - 0.438933
      - 0.022892
      - 0.0
      - 0.650488
    - - 1.0
      - 0.0
      - 0.644092
      - 0.453596
      - 0.101691
    - - 0.409186
      - 0.080836
      - 0.000413
      - 0.1738
      - 1.0
    - - 0.863654
      - 1.0
      - 0.664735
      - 0.519568
      - 1.0
    - - 0.952243
      - 0.0
      - 0.0
      - 0.213946
      - 0.773402
    - - 0.95768
      - 0.900931
      - 0.0
      - 0.116545
      - 1.0
    - - 1.0
      - 0.930582
      - 0.187319
      - 0.063914
      - 0.984422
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
