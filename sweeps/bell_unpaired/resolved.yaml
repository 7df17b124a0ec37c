# math: portable (XLA capped at AVX; aspjax.numerics)
name: bell_unpaired
start_poses:
- 1
random_starts: 0
rates:
- 0.01
- 0.1
- 1.0
seeds: 10
duration: 300.0
conditioned: bell
sensitivity: uniform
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
  dissociation_rate: 0.01
clamp: true
network: null
train:
  hidden: 10
  seed: 0
  steps: 4000
  learning_rate: 0.01
  tolerance: 0.05
world:
  arena: openbox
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
chunk_seconds: 12.0
record_every: 1
block_trials: null
variants: null
