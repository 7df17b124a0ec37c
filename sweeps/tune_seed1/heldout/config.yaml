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
    - - 0.595365
      - 0.584942
      - 0.0
      - 0.550392
      - 0.0
    - - 0.429568
      - 0.0
      - 0.0
      - 0.876589
      - 1.0
    - - 0.958868
      - 0.414732
      - 0.077613
      - 0.0
      - 1.0
    - - 1.0
      - 0.640162
      - 0.227582
      - 0.444031
      - 1.0
    - - 0.0
      - 0.47055
      - 0.155544
      - 1.0
      - 0.768078
    - - 0.214925
      - 1.0
      - 0.493645
      - 0.0
      - 1.0
    - - 0.0
      - 0.617095
      - 0.183633
      - 0.0
      - 1.0
    - - 0.290207
      - 0.37101
      - 0.0
      - 0.293882
      - 0.579029
    - - 0.866119
      - 1.0
      - 0.732056
      - 0.033272
      - 0.818882
    - - 0.762816
      - 1.0
      - 0.16082
      - 0.0
      - 0.0
    - - 0.621204
      - 0.0
      - 0.415635
      - 1.0
      - 0.170006
    - - 0.681708
      - 0.725479
      - 0.03273
      - 0.617102
      - 0.353453
    - - 1.0
      - 0.0
      - 0.422873
      - 0.766394
      - 0.0
    - - 0.461776
      - 0.209801
      - 0.0
      - 0.124053
      - 1.0
    - - 0.872962
      - 0.830932
      - 0.436793
      - 0.459143
      - 0.99975
    - - 0.956913
      - 0.0
      - 0.071648
      - 0.345008
      - 0.860657
    - - 0.982443
      - 0.552939
      - 0.292472
      - 0.002912
      - 1.0
    - - 0.964087
      - 0.445094
      - 0.307097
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
