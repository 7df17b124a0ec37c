# The paper's Section 4 experiment from many starts: the population-level claims. The same
# set-up as configs/paper.yaml (bay, 0.9 m wide, 0.3 m dead ends; Table 1; Eq. 9; the
# reflex trained on the fly), from 60 seeded random starts x 5 ARs x 8 seeds x 5 minutes
# = 2,400 trials. The starts are the independent units (docs/metrics.md).
#
# Sized before it ran, by `python benchmarks/power_starts.py` (docs/metrics.md, "The
# paper's claims from many starts"): the target is a median 99 % two-stage interval at
# most 20 percentage points wide for the AR-0.01 and AR-1 reductions (so that an interval
# can fit inside the paper's ±15-point band), under both pilots (the paper sweep's three
# starts, and the robustness study's 18 kinematic bay starts). The fewest trials that meet
# it: 60 starts x 4 seeds (widths 14.0 / 16.0 points under the paper pilot). A second
# criterion, found when that design ran (not from its verdicts): the placebo deals a start's
# rate-0 seeds into a claim's arms, up to 5 (the turning trend), so each start needs at
# least 5 seeds, and with 4 the four-arm placebos had one seed an arm. So 8 seeds (widths
# 11.0 / 10.7 points), the next row of the power table.
start_poses: []
random_starts: 60
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 8
duration: 300.0        # s: 9375 control steps of 32 ms
sensitivity: table1    # the paper's Table 1
clamp: true            # Eq. 9
network: null          # train the touch reflex on the fly (aspjax-train's defaults)
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}   # Webots slipNoise and sonar lookup-table noise
base_seed: 0
chunk_seconds: 12.0
record_every: 5
