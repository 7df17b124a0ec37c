# math: portable (XLA capped at AVX; aspjax.numerics)
name: rules
start_poses: []
random_starts: 30
rates:
- 0.0
- 0.1
- 0.3
- 1.0
- 2.0
seeds: 1
placebo_seeds: 3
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
  - name: asp
    rule:
      kind: asp
  - name: asp table1_mirrored
    rule:
      kind: asp
    sensitivity: table1_mirrored
  - name: asp table1_shuffled
    rule:
      kind: asp
    sensitivity: table1_shuffled
    rates:
    - 0.0
    - 0.03
    - 0.3
    - 1.0
    - 2.0
  - name: asp_touch_target
    rule:
      kind: asp_touch_target
    rates:
    - 0.0
    - 0.003
    - 0.3
    - 1.0
    - 2.0
  - name: rescorla_wagner
    rule:
      kind: rescorla_wagner
    rates:
    - 0.0
    - 0.001
    - 0.3
    - 1.0
    - 2.0
  - name: rescorla_wagner_s
    rule:
      kind: rescorla_wagner_s
  - name: rescorla_wagner_touch
    rule:
      kind: rescorla_wagner_touch
    rates:
    - 0.0
    - 0.03
    - 0.3
    - 1.0
    - 2.0
  - name: hebbian
    rule:
      kind: hebbian
    rates:
    - 0.0
    - 0.003
    - 0.03
    - 0.1
    - 2.0
  - name: ico
    rule:
      kind: ico
    rates:
    - 0.0
    - 0.1
    - 0.3
    - 1.0
    - 10.0
  - name: three_factor
    rule:
      kind: three_factor
    rates:
    - 0.0
    - 0.01
    - 3.0
    - 10.0
    - 30.0
  - name: oracle
    rule:
      kind: oracle
    rates:
    - 0.0
    - 0.25
    - 0.5
    - 0.75
    - 1.0
