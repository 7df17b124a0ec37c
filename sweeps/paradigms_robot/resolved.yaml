# math: portable (XLA capped at AVX; aspjax.numerics)
name: paradigms_robot
start_poses: []
random_starts: 20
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
  - name: asp blocking experimental
    rule:
      kind: asp
    rates:
    - 2.0
    phases.first_sonars: even
    phases.test_sonars: odd
  - name: asp blocking_matched experimental
    rule:
      kind: asp
    rates:
    - 2.0
    phases.first_sonars: even
    phases.first_network_blind: true
    phases.test_sonars: odd
  - name: asp blocking control
    rule:
      kind: asp
    rates:
    - 2.0
    phases.first_sonars: none
    phases.test_sonars: odd
  - name: asp latent_inhibition experimental
    rule:
      kind: asp
    rates:
    - 2.0
    phases.first_touch_teaches: false
  - name: asp latent_inhibition control
    rule:
      kind: asp
    rates:
    - 2.0
    phases.first_sonars: none
    phases.first_touch_teaches: false
  - name: rescorla_wagner_touch blocking experimental
    rule:
      kind: rescorla_wagner_touch
    phases.first_sonars: even
    phases.test_sonars: odd
  - name: rescorla_wagner_touch blocking_matched experimental
    rule:
      kind: rescorla_wagner_touch
    phases.first_sonars: even
    phases.first_network_blind: true
    phases.test_sonars: odd
  - name: rescorla_wagner_touch blocking control
    rule:
      kind: rescorla_wagner_touch
    phases.first_sonars: none
    phases.test_sonars: odd
  - name: rescorla_wagner_touch latent_inhibition experimental
    rule:
      kind: rescorla_wagner_touch
    phases.first_touch_teaches: false
  - name: rescorla_wagner_touch latent_inhibition control
    rule:
      kind: rescorla_wagner_touch
    phases.first_sonars: none
    phases.first_touch_teaches: false
  - name: hebbian latent_inhibition experimental
    rule:
      kind: hebbian
    rates:
    - 0.03
    phases.first_touch_teaches: false
  - name: hebbian latent_inhibition control
    rule:
      kind: hebbian
    rates:
    - 0.03
    phases.first_sonars: none
    phases.first_touch_teaches: false
