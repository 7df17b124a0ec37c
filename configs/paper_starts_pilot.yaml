# The pilot that sized configs/paper_starts.yaml over networks and starts (configs/power_starts.py):
# the paper's Section 4 set-up (as configs/paper_starts.yaml) with 10 reflex networks
# (training seeds 0-9, each trained as `train:` says) crossed with 10 seeded random starts,
# 5 ARs x 4 seeds x 5 minutes = 2,000 trials. Its between-network and between-start
# variances go into the power argument; its verdicts are not the study's.
start_poses: []
random_starts: 10
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 4
duration: 300.0
sensitivity: table1
clamp: true
network: null
train: {hidden: 10, seed: 0, steps: 4000}
networks: 10
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 12.0
record_every: 5
