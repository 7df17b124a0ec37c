# The paper's Section 4 experiment (Fig. 2): 3 start positions x 5 association rates
# x 30 runs x 5 minutes. The arena is the member of the family (docs/modelling.md) that
# the AR-0 baseline criterion picked in the robustness study (sweeps/robustness/baseline.csv:
# bay, 0.9 m wide, 0.3 m deep dead ends); the starts are its three seeded random ones.
start_poses: []
random_starts: 3
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0        # s: 9375 control steps of 32 ms
sensitivity: table1    # the paper's Table 1
clamp: true            # Eq. 9
network: null          # train the touch reflex on the fly (aspjax-train's defaults)
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}   # Webots slipNoise and sonar lookup-table noise
base_seed: 0
chunk_seconds: 12.0
record_every: 5
