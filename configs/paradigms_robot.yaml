# The robot analogues of two paradigms (docs/paradigms.md), through aspjax.sweep.
# - Blocking: the even sonars alone for the first 150 s, then all 16; the test: the odd
#   sonars' degree of association at the end; control: no sonar in the first 150 s.
#   "blocking_matched" is the same with the network blind to the sonars in the first
#   150 s (phases.first_network_blind; the rule still reads the even ones), so that its
#   first phase's behaviour, and its touch, is the control's trial for trial; both are
#   reported with the touch exposure of each group and phase.
# - Latent inhibition: every sonar reads in the first 150 s but the rule is given no touch
#   (a CS pre-exposure); the test: every sonar's degree of association; control: no sonar
#   in the first 150 s, and no touch to the rule either. The touch-gated rules learn
#   nothing without touch, so their two groups are identical by construction; Oja's rule
#   learns without touch and is the test.
# Each rule at its rate in the 300-s calibration of 2026-12-24 (sweeps/rules_calibration:
# ASP 2, the touch-gated delta rule 1, Oja 0.03), on the rules study's held-out bay from 5
# reflex networks (training seeds 0-4) crossed with 20 seeded random starts (the
# independent units) x 1 seed x 300 s, the studies' design (configs/robustness.yaml,
# sized by `python configs/power_starts.py --studies`, issue 52). Chosen before it was run.
# aspjax-sweep configs/paradigms_robot.yaml, then aspjax-paradigms configs/paradigms.yaml
# puts its effects into sweeps/paradigms/paradigms.md.
start_poses: []
random_starts: 20
rates: [1.0]
seeds: 1
duration: 300.0
sensitivity: table1
train: {hidden: 10, seed: 0, steps: 4000}
networks: 5
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 60.0
record_every: 375
phases: {first_seconds: 150.0}
variants:
  named:
    - {name: asp blocking experimental, rule: {kind: asp}, rates: [2.0], phases.first_sonars: even, phases.test_sonars: odd}
    - {name: asp blocking_matched experimental, rule: {kind: asp}, rates: [2.0], phases.first_sonars: even, phases.first_network_blind: true, phases.test_sonars: odd}
    - {name: asp blocking control, rule: {kind: asp}, rates: [2.0], phases.first_sonars: none, phases.test_sonars: odd}
    - {name: asp latent_inhibition experimental, rule: {kind: asp}, rates: [2.0], phases.first_touch_teaches: false}
    - {name: asp latent_inhibition control, rule: {kind: asp}, rates: [2.0], phases.first_sonars: none, phases.first_touch_teaches: false}
    - {name: rescorla_wagner_touch blocking experimental, rule: {kind: rescorla_wagner_touch}, phases.first_sonars: even, phases.test_sonars: odd}
    - {name: rescorla_wagner_touch blocking_matched experimental, rule: {kind: rescorla_wagner_touch}, phases.first_sonars: even, phases.first_network_blind: true, phases.test_sonars: odd}
    - {name: rescorla_wagner_touch blocking control, rule: {kind: rescorla_wagner_touch}, phases.first_sonars: none, phases.test_sonars: odd}
    - {name: rescorla_wagner_touch latent_inhibition experimental, rule: {kind: rescorla_wagner_touch}, phases.first_touch_teaches: false}
    - {name: rescorla_wagner_touch latent_inhibition control, rule: {kind: rescorla_wagner_touch}, phases.first_sonars: none, phases.first_touch_teaches: false}
    - {name: hebbian latent_inhibition experimental, rule: {kind: hebbian}, rates: [0.03], phases.first_touch_teaches: false}
    - {name: hebbian latent_inhibition control, rule: {kind: hebbian}, rates: [0.03], phases.first_sonars: none, phases.first_touch_teaches: false}
