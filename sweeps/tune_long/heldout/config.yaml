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
      - 0.615312
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 1.0
    - - 1.0
      - 1.0
      - 0.0
      - 1.0
      - 0.070432
    - - 1.0
      - 0.759837
      - 0.0
      - 0.146583
      - 0.0
    - - 1.0
      - 1.0
      - 1.0
      - 0.0
      - 0.0
    - - 0.082093
      - 0.911501
      - 1.0
      - 0.841109
      - 0.0
    - - 0.610623
      - 0.542194
      - 0.819116
      - 0.54416
      - 0.0
    - - 0.0
      - 0.668676
      - 1.0
      - 1.0
      - 0.0
    - - 0.0
      - 1.0
      - 0.0
      - 1.0
      - 0.577443
    - - 0.0
      - 0.426606
      - 0.89169
      - 0.0
      - 0.0
    - - 0.0
      - 0.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 1.0
      - 1.0
      - 0.825389
      - 0.0
    - - 0.0
      - 0.364417
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.501663
      - 0.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.45393
      - 1.0
    - - 0.262611
      - 1.0
      - 1.0
      - 0.0
      - 0.511246
    - - 0.0
      - 0.0
      - 0.559416
      - 1.0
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
