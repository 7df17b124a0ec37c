# The paper's Section 4 experiment from many starts and many networks: the population-level
# claims. The same set-up as configs/paper.yaml (bay, 0.9 m wide, 0.3 m dead ends; Table 1;
# Eq. 9; the reflex trained on the fly), run by 10 reflex networks (training seeds 0-9, each
# trained as `train:` says) crossed with 30 seeded random starts x 5 ARs x 4 seeds x 5
# minutes = 6,000 trials. Networks and starts are both random factors (docs/metrics.md,
# "Networks and starts"); the intervals are the pigeonhole bootstrap's.
#
# Sized before it ran, by `python configs/power_starts.py --crossed` on the pilot of 10
# networks x 10 starts x 4 seeds (configs/paper_starts_pilot.yaml, sweeps/paper_starts_pilot).
# The pilot's shares of the collisions' variance (networks / starts / network x start /
# seeds): AR 0: 0.00 / 0.72 / 0.07 / 0.21; AR 0.01: 0.00 / 0.11 / 0.01 / 0.89; AR 1:
# 0.51 / 0.12 / 0.11 / 0.26: between networks the reflex alone hardly varies, ASP's effect
# at AR 1 does. The target, as for the one-network design: a median 99 % interval at most
# 20 points wide for the AR-0.01 and AR-1 reductions. The fewest trials that meet it: 10
# networks x 30 starts x 2 seeds (widths 4.9 / 4.2 points); the second criterion of the
# one-network design (a placebo deals a unit's rate-0 seeds into a reduction's two arms, at
# least 2 seeds an arm) makes it 4 seeds (widths 4.6 / 3.8 points). `placebo_seeds: 12`
# adds 12 fresh rate-0 runs per unit for the placebo alone (aspjax/reports/placebo.py): 16
# rate-0 seeds a unit, so 4 independent replications of a two-arm claim (2 seeds per unit
# and arm), 2 of a four-arm one, 1 of a five-arm one; the design's own trials stay as they were.
start_poses: []
random_starts: 30
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 4
placebo_seeds: 12
duration: 300.0        # s: 9375 control steps of 32 ms
sensitivity: table1    # the paper's Table 1
clamp: true            # Eq. 9
network: null          # train the touch reflex on the fly (aspjax-train's defaults)
train: {hidden: 10, seed: 0, steps: 4000}
networks: 10
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}   # Webots slipNoise and sonar lookup-table noise
base_seed: 0
chunk_seconds: 12.0
record_every: 5
