# Experiment 1 (bell) with the opt-in CS-without-US dissociation term (beta = 0.01,
# docs/modelling.md); otherwise identical to configs/bell.yaml.
start_poses: [1]
conditioned: bell
sensitivity: uniform
bell: {phase_seconds: 60.0, period: 10.0, pressed: 3.0}
rates: [0.01, 0.1, 1.0]
seeds: 10
duration: 300.0
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: openbox, slip_noise: 0.1, sonar_noise: 0.1}
chunk_seconds: 12.0
record_every: 1
rule: {kind: asp, dissociation_rate: 0.01}
