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
    - - 0.851225
      - 0.445003
      - 0.122965
      - 0.534487
      - 0.094806
    - - 0.676557
      - 0.163694
      - 0.0
      - 0.767723
      - 1.0
    - - 0.866027
      - 0.422866
      - 0.0
      - 0.0
      - 1.0
    - - 0.844019
      - 0.849701
      - 0.30506
      - 0.914167
      - 1.0
    - - 0.0
      - 0.925218
      - 0.304197
      - 1.0
      - 0.769883
    - - 0.205701
      - 1.0
      - 0.564631
      - 0.0
      - 1.0
    - - 0.0
      - 0.871748
      - 0.302079
      - 0.0
      - 1.0
    - - 0.279528
      - 0.064399
      - 0.0
      - 0.351052
      - 0.95413
    - - 0.862753
      - 1.0
      - 0.714588
      - 0.0
      - 0.687774
    - - 0.74473
      - 0.933636
      - 0.110595
      - 0.0
      - 0.0
    - - 0.479983
      - 0.0
      - 0.303725
      - 0.744717
      - 0.400537
    - - 0.567457
      - 0.320547
      - 0.0
      - 0.283649
      - 0.300055
    - - 1.0
      - 0.0
      - 0.120994
      - 0.614399
      - 0.0
    - - 0.586352
      - 0.075031
      - 0.0
      - 0.142972
      - 1.0
    - - 0.718219
      - 0.582894
      - 0.62858
      - 0.536332
      - 1.0
    - - 0.891968
      - 0.0
      - 0.0
      - 0.528676
      - 0.790531
    - - 1.0
      - 0.416625
      - 0.074428
      - 0.026042
      - 0.987285
    - - 1.0
      - 0.244788
      - 0.111628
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
