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
    - - 0.0
      - 0.0
      - 0.0
      - 0.358569
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.215105
      - 1.0
    - - 1.0
      - 1.0
      - 0.001556
      - 0.0
      - 1.0
    - - 1.0
      - 0.236374
      - 0.0
      - 0.443765
      - 0.0
    - - 0.813668
      - 1.0
      - 0.725808
      - 0.0
      - 0.0
    - - 0.280718
      - 0.0
      - 0.796103
      - 1.0
      - 0.0
    - - 0.403581
      - 1.0
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 0.0
      - 0.479393
      - 1.0
      - 0.305341
    - - 0.309319
      - 0.765837
      - 0.572508
      - 1.0
      - 0.393045
    - - 0.0
      - 0.635598
      - 0.081754
      - 0.031951
      - 0.0
    - - 0.0
      - 1.0
      - 0.576744
      - 0.795936
      - 0.766714
    - - 0.601955
      - 0.960946
      - 0.294652
      - 0.0
      - 0.106961
    - - 0.0
      - 0.046217
      - 1.0
      - 1.0
      - 0.802545
    - - 0.0
      - 0.155258
      - 0.414528
      - 0.820134
      - 1.0
    - - 0.0
      - 0.0
      - 0.806141
      - 1.0
      - 1.0
    - - 0.022287
      - 0.0
      - 0.330159
      - 0.146573
      - 1.0
    - - 0.0
      - 1.0
      - 1.0
      - 0.0
      - 0.476657
    - - 0.0
      - 0.069483
      - 0.989574
      - 0.159078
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
