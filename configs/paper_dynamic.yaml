# The paper's Section 4 experiment (Fig. 2) as configs/paper.yaml, with the dynamic drive
# (docs/modelling.md, "Drive"): the wheels push the world-file masses through ground
# friction and the walls push back with friction, instead of the wheels setting the
# velocity. Everything else, arena and starts included, is paper.yaml's.
start_poses: []
random_starts: 3
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0        # s: 9375 control steps of 32 ms
sensitivity: table1    # the paper's Table 1
clamp: true            # Eq. 9
network: null          # train the touch reflex on the fly (aspjax-train's defaults)
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1, drive: dynamic}   # Webots slipNoise, sonar noise; dynamic drive
base_seed: 0
chunk_seconds: 12.0
record_every: 5
