# The first reproduction's experiment (configs/paper_corridor.yaml) with the opt-in CS-without-US dissociation
# term of aspjax.plasticity.asp_update (beta = 0.01, docs/modelling.md), which the paper
# describes and leaves out.
start_poses: [1, 2, 3]
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0
rule: {kind: asp, dissociation_rate: 0.01}
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}
chunk_seconds: 12.0
record_every: 5
