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
      - 0.141108
      - 0.0
      - 1.0
      - 1.0
    - - 0.0
      - 0.115847
      - 0.056575
      - 0.453054
      - 1.0
    - - 1.0
      - 1.0
      - 0.0
      - 0.651444
      - 0.0
    - - 1.0
      - 0.879071
      - 0.0
      - 0.118006
      - 0.0
    - - 0.531275
      - 1.0
      - 0.999204
      - 0.0
      - 0.0
    - - 0.01214
      - 0.0
      - 0.743378
      - 1.0
      - 0.0
    - - 0.228174
      - 0.411431
      - 1.0
      - 1.0
      - 0.513682
    - - 0.0
      - 0.093737
      - 0.909559
      - 0.877205
      - 0.0
    - - 0.0
      - 1.0
      - 0.537887
      - 0.724113
      - 0.663473
    - - 0.0
      - 0.867382
      - 0.450714
      - 0.0
      - 0.0
    - - 0.0
      - 0.470564
      - 0.935672
      - 0.912861
      - 0.791054
    - - 0.0
      - 1.0
      - 0.54691
      - 0.0
      - 0.0
    - - 0.0
      - 0.00397
      - 0.785111
      - 1.0
      - 1.0
    - - 0.0
      - 0.0
      - 0.0
      - 0.443725
      - 1.0
    - - 0.167306
      - 0.0
      - 1.0
      - 1.0
      - 1.0
    - - 0.036788
      - 0.116799
      - 0.496868
      - 0.272982
      - 1.0
    - - 0.0
      - 0.80776
      - 0.370343
      - 0.187759
      - 1.0
    - - 0.0
      - 0.298888
      - 0.748109
      - 0.117867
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
