# Plasticity rules compared on the paper's set-up (docs/rules.md): no plasticity, ASP
# (Eq. 8), ASP with the CS-without-US dissociation term, the oracle (the conditioned
# weights at w' + a (w'' - w') from the first step), Oja's Hebbian rule and the
# Rescorla-Wagner delta rule, each at the sweep's five rates (its own meaning of the rate:
# aspjax.plasticity.RULES), 3 seeded random starts x 30 seeds x 300 s, in three arenas of
# the family: the paper sweep's (bay, 0.9 m wide, 0.3 m dead ends) and the two other
# layouts at the same width and depth. Chosen before any rule was run: the paper's arena,
# and the other layouts with only the layout changed.
start_poses: []
random_starts: 3
rates: [0.0, 0.001, 0.01, 0.1, 1.0]
seeds: 30
duration: 300.0
sensitivity: table1
clamp: true
train: {hidden: 10, seed: 0, steps: 4000}
world: {arena: bay, corridor_width: 0.9, dead_end_depth: 0.3, slip_noise: 0.1, sonar_noise: 0.1}
base_seed: 0
chunk_seconds: 60.0
record_every: 375       # a trace sample every 12 s, as in the robustness study
variants:
  grid:
    rule:
      - {kind: none}
      - {kind: asp}
      - {kind: asp, dissociation_rate: 0.01}
      - {kind: oracle}
      - {kind: hebbian}
      - {kind: rescorla_wagner}
    world.arena: [bay, corridor, horseshoe]
