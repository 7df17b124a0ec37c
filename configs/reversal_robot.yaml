# Reversal learning in the arena (docs/paradigms.md, "Reversal in the arena"), through
# aspjax.sweep: at 150 s the sonars' wiring is swapped left/right (sonar ds_j's input reads
# what ds_(15-j) senses: phases.swap_after), so that what a rule has learned in the first
# 150 s steers the robot toward the walls it should avoid; the control runs the same
# trials without the swap. The measure: contact time and collisions over 150-300 s
# (trials.csv's second-phase columns; the phases' first 150 s change nothing but define
# the boundary), experimental against control. Each rule at its rate in the 300-s
# calibration (sweeps/rules_calibration/calibration.md: ASP 2, ICO 10, the three-factor
# rule 3, the touch-gated delta rule 1, Oja 0.03), ASP also with the CS-without-US term
# beta = 0.01 (the arena's value, docs/extinction.md), on the rules study's held-out bay
# from 5 reflex networks (training seeds 0-4) crossed with 30 seeded random starts (the
# independent units) x 1 seed x 300 s. Chosen before it was run.
# aspjax-sweep configs/reversal_robot.yaml, then aspjax-paradigms configs/paradigms.yaml
# puts its effects into sweeps/paradigms/paradigms.md.
start_poses: []
random_starts: 30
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
    - {name: asp reversal experimental, rule: {kind: asp}, rates: [2.0], phases.swap_after: 150.0}
    - {name: asp reversal control, rule: {kind: asp}, rates: [2.0]}
    - {name: asp_dissociation reversal experimental, rule: {kind: asp, dissociation_rate: 0.01}, rates: [2.0], phases.swap_after: 150.0}
    - {name: asp_dissociation reversal control, rule: {kind: asp, dissociation_rate: 0.01}, rates: [2.0]}
    - {name: ico reversal experimental, rule: {kind: ico}, rates: [10.0], phases.swap_after: 150.0}
    - {name: ico reversal control, rule: {kind: ico}, rates: [10.0]}
    - {name: three_factor reversal experimental, rule: {kind: three_factor}, rates: [3.0], phases.swap_after: 150.0}
    - {name: three_factor reversal control, rule: {kind: three_factor}, rates: [3.0]}
    - {name: rescorla_wagner_touch reversal experimental, rule: {kind: rescorla_wagner_touch}, rates: [1.0], phases.swap_after: 150.0}
    - {name: rescorla_wagner_touch reversal control, rule: {kind: rescorla_wagner_touch}, rates: [1.0]}
    - {name: hebbian reversal experimental, rule: {kind: hebbian}, rates: [0.03], phases.swap_after: 150.0}
    - {name: hebbian reversal control, rule: {kind: hebbian}, rates: [0.03]}
