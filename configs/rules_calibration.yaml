# Each rule's rate, calibrated before the rules are compared (docs/rules.md), on the tune's
# training layouts only (the corridor and horseshoe geometries of configs/tune_sensitivity.yaml;
# never the bay, where the rules are compared): every rule and ablation at 13 rates of a
# half-decade log grid from 1e-6 to 1 (and rate 0, the reflex), 3 reflex networks
# (training seeds 0-2, crossed with everything else) x 10 seeded random starts x 1 seed x
# 60 s per layout (the tune's training trials' length; networks and starts, the
# independent units, rather than seeds; issue 52 asks for >= 3 networks here, the contest
# issue remakes the calibration at its own design). Scored by the tune's per-metre fitness, stated before any run:
# (collisions + 1 x contact s) per metre driven, lower is better; the chosen rate is each
# rule's best positive rate (python -m aspjax.commands.calibrate sweeps/rules_calibration).
# The set-up is the rules comparison's (configs/rules.yaml): no distractors, noise 0.1.
# Variant names: "<rule> @ <layout>". The oracle (a degree, not a learning rate) and
# `none` (no rate) are not calibrated.
start_poses: []
random_starts: 10
rates:
- 0.0
- 1.0e-06
- 3.0e-06
- 1.0e-05
- 3.0e-05
- 0.0001
- 0.0003
- 0.001
- 0.003
- 0.01
- 0.03
- 0.1
- 0.3
- 1.0
seeds: 1
duration: 60.0
sensitivity: table1
clamp: true
train:
  hidden: 10
  seed: 0
  steps: 4000
networks: 3
world:
  arena: corridor
  slip_noise: 0.1
  sonar_noise: 0.1
base_seed: 0
chunk_seconds: 60.0
record_every: 375
variants:
  named:
  - name: asp @ corridor w=0.55 d=0.3
    rule: &id001
      kind: asp
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp @ corridor w=0.9 d=0.1
    rule: *id001
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp @ horseshoe w=0.55 d=0.3
    rule: *id001
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp @ horseshoe w=0.9 d=0.1
    rule: *id001
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_mirrored @ corridor w=0.55 d=0.3
    rule: &id002
      kind: asp
    sensitivity: table1_mirrored
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_mirrored @ corridor w=0.9 d=0.1
    rule: *id002
    sensitivity: table1_mirrored
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_mirrored @ horseshoe w=0.55 d=0.3
    rule: *id002
    sensitivity: table1_mirrored
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_mirrored @ horseshoe w=0.9 d=0.1
    rule: *id002
    sensitivity: table1_mirrored
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_shuffled @ corridor w=0.55 d=0.3
    rule: &id003
      kind: asp
    sensitivity: table1_shuffled
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_shuffled @ corridor w=0.9 d=0.1
    rule: *id003
    sensitivity: table1_shuffled
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp table1_shuffled @ horseshoe w=0.55 d=0.3
    rule: *id003
    sensitivity: table1_shuffled
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp table1_shuffled @ horseshoe w=0.9 d=0.1
    rule: *id003
    sensitivity: table1_shuffled
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp_touch_target @ corridor w=0.55 d=0.3
    rule: &id004
      kind: asp_touch_target
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp_touch_target @ corridor w=0.9 d=0.1
    rule: *id004
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: asp_touch_target @ horseshoe w=0.55 d=0.3
    rule: *id004
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: asp_touch_target @ horseshoe w=0.9 d=0.1
    rule: *id004
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner @ corridor w=0.55 d=0.3
    rule: &id005
      kind: rescorla_wagner
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner @ corridor w=0.9 d=0.1
    rule: *id005
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner @ horseshoe w=0.55 d=0.3
    rule: *id005
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner @ horseshoe w=0.9 d=0.1
    rule: *id005
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_s @ corridor w=0.55 d=0.3
    rule: &id006
      kind: rescorla_wagner_s
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_s @ corridor w=0.9 d=0.1
    rule: *id006
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_s @ horseshoe w=0.55 d=0.3
    rule: *id006
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_s @ horseshoe w=0.9 d=0.1
    rule: *id006
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_touch @ corridor w=0.55 d=0.3
    rule: &id007
      kind: rescorla_wagner_touch
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_touch @ corridor w=0.9 d=0.1
    rule: *id007
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: rescorla_wagner_touch @ horseshoe w=0.55 d=0.3
    rule: *id007
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: rescorla_wagner_touch @ horseshoe w=0.9 d=0.1
    rule: *id007
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: hebbian @ corridor w=0.55 d=0.3
    rule: &id008
      kind: hebbian
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: hebbian @ corridor w=0.9 d=0.1
    rule: *id008
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: hebbian @ horseshoe w=0.55 d=0.3
    rule: *id008
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: hebbian @ horseshoe w=0.9 d=0.1
    rule: *id008
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: ico @ corridor w=0.55 d=0.3
    rule: &id009
      kind: ico
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: ico @ corridor w=0.9 d=0.1
    rule: *id009
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: ico @ horseshoe w=0.55 d=0.3
    rule: *id009
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: ico @ horseshoe w=0.9 d=0.1
    rule: *id009
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: three_factor @ corridor w=0.55 d=0.3
    rule: &id010
      kind: three_factor
    world.arena: corridor
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: three_factor @ corridor w=0.9 d=0.1
    rule: *id010
    world.arena: corridor
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
  - name: three_factor @ horseshoe w=0.55 d=0.3
    rule: *id010
    world.arena: horseshoe
    world.corridor_width: 0.55
    world.dead_end_depth: 0.3
  - name: three_factor @ horseshoe w=0.9 d=0.1
    rule: *id010
    world.arena: horseshoe
    world.corridor_width: 0.9
    world.dead_end_depth: 0.1
