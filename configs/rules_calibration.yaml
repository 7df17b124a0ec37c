# Each rule's rate, calibrated before the rules are compared (docs/rules.md), at the contest's
# own length, on the tune's training layouts only (the corridor and horseshoe geometries of
# configs/tune_sensitivity.yaml; never the bay, where the rules are compared): every rule and
# ablation at 10 half-decade rates and rate 0 (the reflex), up to the top of its admissible
# range (aspjax.plasticity.RULES): 1e-4 ... 1 and 2 for the rules whose step is bounded by 2
# (ASP, its ablations, the delta rules, Oja), 3e-3 ... 100 for ICO and the three-factor rule,
# whose rate bounds nothing; 3 reflex networks (training seeds 0-2, crossed with everything
# else) x 10 seeded random starts x 1 seed x 300 s per layout (the contest's trials' length),
# 120 (network, layout x start) cells per rule. Scored by a fitness stated before any run
# (docs/rules.md, aspjax/tune/calibration.py): (collisions + 1 x contact s) per metre driven,
# divided by the share of the reflex's explored area the rule keeps; lower is better. The
# chosen rate is each rule's best positive rate at which no trial diverged; the flat set (the
# rates whose interval overlaps the best one's) gives the contest its grid
# (python -m aspjax.commands.calibrate sweeps/rules_calibration). The set-up is the
# contest's (configs/rules.yaml): no distractors, noise 0.1. Variant names: "<rule> @ <layout>".
# The oracle (a degree, not a learning rate) and `none` (no rate) are not calibrated.
start_poses: []
random_starts: 10
rates: [0.0, 0.0001, 0.0003, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 2.0]
seeds: 1
duration: 300.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
networks: 3
world: {arena: corridor, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 60.0
record_every: 375
variants:
  named:
  - name: asp @ corridor w=0.55 d=0.3
    rule: {kind: asp}
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp @ corridor w=0.9 d=0.1
    rule: {kind: asp}
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp @ horseshoe w=0.55 d=0.3
    rule: {kind: asp}
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp @ horseshoe w=0.9 d=0.1
    rule: {kind: asp}
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_mirrored @ corridor w=0.55 d=0.3
    rule: {kind: asp}
    sensitivity: table1_mirrored
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_mirrored @ corridor w=0.9 d=0.1
    rule: {kind: asp}
    sensitivity: table1_mirrored
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_mirrored @ horseshoe w=0.55 d=0.3
    rule: {kind: asp}
    sensitivity: table1_mirrored
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_mirrored @ horseshoe w=0.9 d=0.1
    rule: {kind: asp}
    sensitivity: table1_mirrored
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_shuffled @ corridor w=0.55 d=0.3
    rule: {kind: asp}
    sensitivity: table1_shuffled
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_shuffled @ corridor w=0.9 d=0.1
    rule: {kind: asp}
    sensitivity: table1_shuffled
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_shuffled @ horseshoe w=0.55 d=0.3
    rule: {kind: asp}
    sensitivity: table1_shuffled
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_shuffled @ horseshoe w=0.9 d=0.1
    rule: {kind: asp}
    sensitivity: table1_shuffled
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp_touch_target @ corridor w=0.55 d=0.3
    rule: {kind: asp_touch_target}
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp_touch_target @ corridor w=0.9 d=0.1
    rule: {kind: asp_touch_target}
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp_touch_target @ horseshoe w=0.55 d=0.3
    rule: {kind: asp_touch_target}
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp_touch_target @ horseshoe w=0.9 d=0.1
    rule: {kind: asp_touch_target}
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner @ corridor w=0.55 d=0.3
    rule: {kind: rescorla_wagner}
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner @ corridor w=0.9 d=0.1
    rule: {kind: rescorla_wagner}
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner @ horseshoe w=0.55 d=0.3
    rule: {kind: rescorla_wagner}
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner @ horseshoe w=0.9 d=0.1
    rule: {kind: rescorla_wagner}
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_s @ corridor w=0.55 d=0.3
    rule: {kind: rescorla_wagner_s}
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_s @ corridor w=0.9 d=0.1
    rule: {kind: rescorla_wagner_s}
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_s @ horseshoe w=0.55 d=0.3
    rule: {kind: rescorla_wagner_s}
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_s @ horseshoe w=0.9 d=0.1
    rule: {kind: rescorla_wagner_s}
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_touch @ corridor w=0.55 d=0.3
    rule: {kind: rescorla_wagner_touch}
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_touch @ corridor w=0.9 d=0.1
    rule: {kind: rescorla_wagner_touch}
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_touch @ horseshoe w=0.55 d=0.3
    rule: {kind: rescorla_wagner_touch}
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_touch @ horseshoe w=0.9 d=0.1
    rule: {kind: rescorla_wagner_touch}
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: hebbian @ corridor w=0.55 d=0.3
    rule: {kind: hebbian}
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: hebbian @ corridor w=0.9 d=0.1
    rule: {kind: hebbian}
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: hebbian @ horseshoe w=0.55 d=0.3
    rule: {kind: hebbian}
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: hebbian @ horseshoe w=0.9 d=0.1
    rule: {kind: hebbian}
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: ico @ corridor w=0.55 d=0.3
    rule: {kind: ico}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: ico @ corridor w=0.9 d=0.1
    rule: {kind: ico}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: ico @ horseshoe w=0.55 d=0.3
    rule: {kind: ico}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: ico @ horseshoe w=0.9 d=0.1
    rule: {kind: ico}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: three_factor @ corridor w=0.55 d=0.3
    rule: {kind: three_factor}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: three_factor @ corridor w=0.9 d=0.1
    rule: {kind: three_factor}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: three_factor @ horseshoe w=0.55 d=0.3
    rule: {kind: three_factor}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: three_factor @ horseshoe w=0.9 d=0.1
    rule: {kind: three_factor}
    rates: [0.0, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
