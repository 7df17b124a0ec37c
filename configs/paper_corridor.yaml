# The first reproduction of the paper's Section 4 experiment (Fig. 2): 3 named start positions
# x 5 association rates x 30 runs x 5 minutes in the hand-made corridor arena. Superseded as
# the paper sweep by configs/paper.yaml (the arena chosen by the AR-0 baseline, docs/modelling.md);
# kept because docs/extinction.md and the replay gallery refer to its trials.
start_poses: [1, 2, 3]
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0        # s: 9375 control steps of 32 ms
sensitivity: table1    # the paper's Table 1
clamp: true            # Eq. 9
network: null          # train the touch reflex on the fly (aspjax-train's defaults)
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}   # Webots slipNoise and sonar lookup-table noise
base_seed: 0
chunk_seconds: 12.0
record_every: 5
