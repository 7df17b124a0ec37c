# The contest of plasticity rules (docs/rules.md): every rule, the two touch-gated rivals (ico,
# three_factor) and the five ablations of ASP, each at 0 and four rates from the calibration
# at the contest's own length (sweeps/rules_calibration/calibration.md, 300-s trials on the
# tune's training layouts, a fitness that counts exploration): its chosen rate, both ends of
# its flat set (the rates whose interval overlaps the best one's), an ablation's parent's
# chosen rate (so that gating, the S mask and the target each compare at one rate), then the
# grid's nearest rates (aspjax.tune.calibration.contest_rates; tests/test_contest.py checks
# these grids against calibration.csv). Compared on the held-out bay (the paper sweep's
# arena, 0.9 m wide, 0.3 m dead ends), never calibrated on, from 5 reflex networks (training
# seeds 0-4) crossed with 30 seeded random starts (the independent units) x 1 seed x 300 s,
# with 3 fresh rate-0 runs per unit for the placebo. The contrasts and how they are read
# (simultaneous intervals, equivalence bounds, contact and exploration together):
# configs/rules_contrasts.yaml and docs/rules.md, fixed before this ran. The oracle is a
# degree of association, not a learning rate: its grid is the degrees 0 ... 1.
start_poses: []
random_starts: 30
rates: [0.0, 0.1, 0.3, 1.0, 2.0]
seeds: 1
placebo_seeds: 3
duration: 300.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
networks: 5
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 60.0
record_every: 375
variants:
  named:
    - {name: asp, rule: {kind: asp}}
    - {name: asp table1_mirrored, rule: {kind: asp}, sensitivity: table1_mirrored}
    - {name: asp table1_shuffled, rule: {kind: asp}, sensitivity: table1_shuffled, rates: [0.0, 0.03, 0.3, 1.0, 2.0]}
    - {name: asp_touch_target, rule: {kind: asp_touch_target}, rates: [0.0, 0.003, 0.3, 1.0, 2.0]}
    - {name: rescorla_wagner, rule: {kind: rescorla_wagner}, rates: [0.0, 0.001, 0.3, 1.0, 2.0]}
    - {name: rescorla_wagner_s, rule: {kind: rescorla_wagner_s}}
    - {name: rescorla_wagner_touch, rule: {kind: rescorla_wagner_touch}, rates: [0.0, 0.03, 0.3, 1.0, 2.0]}
    - {name: hebbian, rule: {kind: hebbian}, rates: [0.0, 0.003, 0.03, 0.1, 2.0]}
    - {name: ico, rule: {kind: ico}, rates: [0.0, 0.1, 0.3, 1.0, 10.0]}
    - {name: three_factor, rule: {kind: three_factor}, rates: [0.0, 0.01, 3.0, 10.0, 30.0]}
    - {name: oracle, rule: {kind: oracle}, rates: [0.0, 0.25, 0.5, 0.75, 1.0]}
