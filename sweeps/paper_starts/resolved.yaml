# math: portable (XLA capped at AVX; aspjax.numerics)
name: paper_starts
start_poses: []
random_starts: 30
rates:
- 0.0
- 0.001
- 0.01
- 0.1
- 1.0
seeds: 4
placebo_seeds: 12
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
networks: 10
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
chunk_seconds: 12.0
record_every: 5
block_trials: null
variants: null
