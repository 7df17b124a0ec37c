# math: portable (XLA capped at AVX; aspjax.numerics)
name: rules_calibration
start_poses: []
random_starts: 10
rates:
- 0.0
- 0.0001
- 0.0003
- 0.001
- 0.003
- 0.01
- 0.03
- 0.1
- 0.3
- 1.0
- 2.0
seeds: 1
duration: 300.0
conditioned: sonar
sensitivity: table1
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
networks: 3
world:
  arena: corridor
  corridor_width: null
  dead_end_depth: null
  control_dt: 0.032
  substeps: 1
  slip_noise: 0.1
  sonar_noise: 0.1
  max_wheel_speed: 10.0
  bumper_colliders: false
  drive: kinematic
base_seed: 0
chunk_seconds: 60.0
record_every: 375
block_trials: null
variants:
  named:
  - name: asp @ corridor w=0.55 d=0.3
    rule:
      kind: asp
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp @ corridor w=0.9 d=0.1
    rule:
      kind: asp
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp @ horseshoe w=0.55 d=0.3
    rule:
      kind: asp
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp @ horseshoe w=0.9 d=0.1
    rule:
      kind: asp
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_mirrored @ corridor w=0.55 d=0.3
    rule:
      kind: asp
    sensitivity: table1_mirrored
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_mirrored @ corridor w=0.9 d=0.1
    rule:
      kind: asp
    sensitivity: table1_mirrored
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_mirrored @ horseshoe w=0.55 d=0.3
    rule:
      kind: asp
    sensitivity: table1_mirrored
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_mirrored @ horseshoe w=0.9 d=0.1
    rule:
      kind: asp
    sensitivity: table1_mirrored
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_shuffled @ corridor w=0.55 d=0.3
    rule:
      kind: asp
    sensitivity: table1_shuffled
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_shuffled @ corridor w=0.9 d=0.1
    rule:
      kind: asp
    sensitivity: table1_shuffled
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_shuffled @ horseshoe w=0.55 d=0.3
    rule:
      kind: asp
    sensitivity: table1_shuffled
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_shuffled @ horseshoe w=0.9 d=0.1
    rule:
      kind: asp
    sensitivity: table1_shuffled
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp_touch_target @ corridor w=0.55 d=0.3
    rule:
      kind: asp_touch_target
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp_touch_target @ corridor w=0.9 d=0.1
    rule:
      kind: asp_touch_target
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp_touch_target @ horseshoe w=0.55 d=0.3
    rule:
      kind: asp_touch_target
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp_touch_target @ horseshoe w=0.9 d=0.1
    rule:
      kind: asp_touch_target
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner @ corridor w=0.55 d=0.3
    rule:
      kind: rescorla_wagner
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner @ corridor w=0.9 d=0.1
    rule:
      kind: rescorla_wagner
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner @ horseshoe w=0.55 d=0.3
    rule:
      kind: rescorla_wagner
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner @ horseshoe w=0.9 d=0.1
    rule:
      kind: rescorla_wagner
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_s @ corridor w=0.55 d=0.3
    rule:
      kind: rescorla_wagner_s
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_s @ corridor w=0.9 d=0.1
    rule:
      kind: rescorla_wagner_s
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_s @ horseshoe w=0.55 d=0.3
    rule:
      kind: rescorla_wagner_s
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_s @ horseshoe w=0.9 d=0.1
    rule:
      kind: rescorla_wagner_s
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_touch @ corridor w=0.55 d=0.3
    rule:
      kind: rescorla_wagner_touch
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_touch @ corridor w=0.9 d=0.1
    rule:
      kind: rescorla_wagner_touch
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_touch @ horseshoe w=0.55 d=0.3
    rule:
      kind: rescorla_wagner_touch
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_touch @ horseshoe w=0.9 d=0.1
    rule:
      kind: rescorla_wagner_touch
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: hebbian @ corridor w=0.55 d=0.3
    rule:
      kind: hebbian
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: hebbian @ corridor w=0.9 d=0.1
    rule:
      kind: hebbian
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: hebbian @ horseshoe w=0.55 d=0.3
    rule:
      kind: hebbian
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: hebbian @ horseshoe w=0.9 d=0.1
    rule:
      kind: hebbian
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: ico @ corridor w=0.55 d=0.3
    rule:
      kind: ico
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: ico @ corridor w=0.9 d=0.1
    rule:
      kind: ico
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: ico @ horseshoe w=0.55 d=0.3
    rule:
      kind: ico
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: ico @ horseshoe w=0.9 d=0.1
    rule:
      kind: ico
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: three_factor @ corridor w=0.55 d=0.3
    rule:
      kind: three_factor
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: three_factor @ corridor w=0.9 d=0.1
    rule:
      kind: three_factor
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: three_factor @ horseshoe w=0.55 d=0.3
    rule:
      kind: three_factor
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: three_factor @ horseshoe w=0.9 d=0.1
    rule:
      kind: three_factor
    rates:
    - 0.0
    - 0.003
    - 0.01
    - 0.03
    - 0.1
    - 0.3
    - 1.0
    - 3.0
    - 10.0
    - 30.0
    - 100.0
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
