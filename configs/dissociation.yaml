# Extinction in the corridor: the first reproduction's set-up (configs/paper_corridor.yaml), but the distance
# sensors go blind (read 0) half-way through each trial while the bumps go on, so Eq. 7
# dissociates what was learned.
start_poses: [1, 2, 3]
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0
blind_after: 150.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}
chunk_seconds: 12.0
record_every: 5
