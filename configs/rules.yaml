# The plasticity rules compared fairly (docs/rules.md): every rule, the two touch-gated
# rivals (ico, three_factor) and the five ablations of ASP, each at its own five rates,
# 0 and the four half-decade rates of the calibration grid around its calibrated rate
# (the two below it, it, the one above; shifted down at the grid's top edge, 1), from
# sweeps/rules_calibration/calibration.csv, where each rule's rate was chosen on the
# tune's training layouts by the tune's per-metre fitness. Compared on the held-out bay
# (the paper sweep's arena, 0.9 m wide, 0.3 m dead ends), never calibrated on, from 5
# reflex networks (training seeds 0-4) crossed with 20 seeded random starts (the
# independent units) x 1 seed x 300 s: the studies' design of configs/robustness.yaml, sized
# by `python configs/power_starts.py --studies` (issue 52; the contest issue remakes it at
# its own design), with 3 fresh rate-0 runs per unit for the placebo. The oracle is a
# degree of association, not a learning rate: its grid is the degrees 0 ... 1. Chosen
# before the comparison was run.
start_poses: []
random_starts: 20
rates: [0.0, 0.03, 0.1, 0.3, 1.0]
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
record_every: 375       # a trace sample every 12 s, as in the robustness study
variants:
  named:
    - {name: asp, rule: {kind: asp}}
    - {name: asp table1_mirrored, rule: {kind: asp}, sensitivity: table1_mirrored}
    - {name: asp table1_shuffled, rule: {kind: asp}, sensitivity: table1_shuffled}
    - {name: asp_touch_target, rule: {kind: asp_touch_target}}
    - {name: rescorla_wagner, rule: {kind: rescorla_wagner}, rates: [0.0, 0.01, 0.03, 0.1, 0.3]}
    - {name: rescorla_wagner_s, rule: {kind: rescorla_wagner_s}}
    - {name: rescorla_wagner_touch, rule: {kind: rescorla_wagner_touch}}
    - {name: hebbian, rule: {kind: hebbian}}
    - {name: ico, rule: {kind: ico}}
    - {name: three_factor, rule: {kind: three_factor}}
    - {name: oracle, rule: {kind: oracle}, rates: [0.0, 0.25, 0.5, 0.75, 1.0]}
