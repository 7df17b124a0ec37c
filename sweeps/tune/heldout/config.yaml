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
      - 0.134434
      - 0.792319
      - 1.0
    - - 0.0
      - 0.853773
      - 0.161472
      - 0.281401
      - 0.843732
    - - 0.394697
      - 0.594885
      - 0.042129
      - 0.906219
      - 1.0
    - - 0.606675
      - 0.315984
      - 0.291461
      - 0.15654
      - 1.0
    - - 0.274496
      - 1.0
      - 0.817401
      - 0.719111
      - 0.819696
    - - 0.086714
      - 0.0
      - 0.150099
      - 0.878155
      - 0.404888
    - - 0.0
      - 1.0
      - 0.419396
      - 1.0
      - 0.244128
    - - 0.008401
      - 0.40899
      - 0.304096
      - 1.0
      - 0.343704
    - - 0.0
      - 0.769634
      - 0.967873
      - 1.0
      - 0.715853
    - - 0.0
      - 0.331332
      - 0.862821
      - 0.009822
      - 0.10095
    - - 0.0
      - 0.149895
      - 0.248992
      - 1.0
      - 0.0
    - - 0.0
      - 0.0
      - 1.0
      - 0.760395
      - 0.0
    - - 0.0
      - 0.0
      - 0.720887
      - 1.0
      - 1.0
    - - 0.351157
      - 0.0
      - 0.218219
      - 0.673183
      - 1.0
    - - 0.117674
      - 0.09621
      - 0.312744
      - 0.846978
      - 1.0
    - - 0.0
      - 0.0
      - 0.268759
      - 0.0
      - 1.0
    - - 0.122517
      - 0.866713
      - 1.0
      - 0.057105
      - 0.51797
    - - 0.0
      - 0.393803
      - 0.759817
      - 0.420698
      - 0.015505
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
