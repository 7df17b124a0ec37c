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
    - - 0.078744
      - 0.0
      - 0.147341
      - 1.0
      - 1.0
    - - 0.0
      - 0.279461
      - 0.0
      - 1.0
      - 1.0
    - - 1.0
      - 1.0
      - 0.225821
      - 0.0
      - 0.397051
    - - 1.0
      - 0.924187
      - 0.0
      - 0.0
      - 0.0
    - - 1.0
      - 1.0
      - 0.157994
      - 1.0
      - 0.0
    - - 0.0
      - 1.0
      - 0.285544
      - 0.0
      - 0.369159
    - - 0.0
      - 0.355231
      - 1.0
      - 0.57546
      - 0.601315
    - - 0.085878
      - 0.591448
      - 0.833688
      - 0.646887
      - 0.0
    - - 0.0
      - 1.0
      - 0.820034
      - 0.924039
      - 0.314014
    - - 0.226332
      - 1.0
      - 0.0
      - 0.970233
      - 1.0
    - - 0.0
      - 1.0
      - 0.910869
      - 1.0
      - 0.598105
    - - 0.0
      - 0.207525
      - 1.0
      - 0.307307
      - 0.0
    - - 0.0
      - 0.636672
      - 0.716039
      - 1.0
      - 1.0
    - - 0.0
      - 0.542133
      - 1.0
      - 0.755504
      - 1.0
    - - 0.0
      - 0.781043
      - 0.346158
      - 0.765661
      - 1.0
    - - 0.0
      - 0.0
      - 0.23076
      - 0.763253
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
