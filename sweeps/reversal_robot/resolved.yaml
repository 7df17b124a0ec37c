# math: portable (XLA capped at AVX; aspjax.numerics)
name: reversal_robot
start_poses: []
random_starts: 30
rates:
- 1.0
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
phases:
  first_seconds: 150.0
  first_sonars: all
  first_touch_teaches: true
  test_sonars: all
  swap_after: null
  first_network_blind: false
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
networks: 5
world:
  arena: bay
  corridor_width: 0.9
  dead_end_depth: 0.3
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
  - name: asp reversal experimental
    rule:
      kind: asp
    rates:
    - 2.0
    phases.swap_after: 150.0
  - name: asp reversal control
    rule:
      kind: asp
    rates:
    - 2.0
  - name: asp_dissociation reversal experimental
    rule:
      kind: asp
      dissociation_rate: 0.01
    rates:
    - 2.0
    phases.swap_after: 150.0
  - name: asp_dissociation reversal control
    rule:
      kind: asp
      dissociation_rate: 0.01
    rates:
    - 2.0
  - name: ico reversal experimental
    rule:
      kind: ico
    rates:
    - 10.0
    phases.swap_after: 150.0
  - name: ico reversal control
    rule:
      kind: ico
    rates:
    - 10.0
  - name: three_factor reversal experimental
    rule:
      kind: three_factor
    rates:
    - 3.0
    phases.swap_after: 150.0
  - name: three_factor reversal control
    rule:
      kind: three_factor
    rates:
    - 3.0
  - name: rescorla_wagner_touch reversal experimental
    rule:
      kind: rescorla_wagner_touch
    rates:
    - 1.0
    phases.swap_after: 150.0
  - name: rescorla_wagner_touch reversal control
    rule:
      kind: rescorla_wagner_touch
    rates:
    - 1.0
  - name: hebbian reversal experimental
    rule:
      kind: hebbian
    rates:
    - 0.03
    phases.swap_after: 150.0
  - name: hebbian reversal control
    rule:
      kind: hebbian
    rates:
    - 0.03
