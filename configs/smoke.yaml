# Tiny sweep with the paper's shape (3 start poses x 5 rates), used by the tests: seconds.
start_poses: [1, 2, 3]
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 2
duration: 4.8          # s of simulated time per trial (150 control steps)
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}
chunk_seconds: 1.6
record_every: 5
