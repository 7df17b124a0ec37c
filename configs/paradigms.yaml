# The conditioning phenomena battery (docs/paradigms.md): aspjax-paradigms configs/paradigms.yaml
# Every rule of the engine, each at the same rate grid (every rule's rate is a per-trial
# step size in [0, 1]; the table reports the middle rate, every rate is in effects.csv),
# plus ASP with the CS-without-US term beta of docs/extinction.md. The grid, the margin and
# the replication were fixed before the first run.
name: paradigms
networks: 8        # trained networks: the units of the intervals
seeds: 4           # noise seeds per network and group (trial order, intensities)
hidden: 6
jitter: 0.2
margin: 5.0        # % of the unconditioned response
report_rate: 1     # the middle of each grid
figure_rules: [asp, asp_dissociation, rescorla_wagner, ico, hebbian]
rules:
  - {kind: asp}
  - {kind: asp, label: asp_dissociation, parameters: {dissociation_rate: 0.1}}
  - {kind: none, rates: [0.0]}
  - {kind: oracle, rates: [1.0]}
  - {kind: hebbian}
  - {kind: rescorla_wagner}
  - {kind: ico}
  - {kind: three_factor}
  - {kind: rescorla_wagner_touch}
  - {kind: rescorla_wagner_s}
  - {kind: asp_touch_target}
robot: sweeps/paradigms_robot  # the robot analogues (aspjax-sweep configs/paradigms_robot.yaml first)
reversal: sweeps/reversal_robot  # reversal in the arena (aspjax-sweep configs/reversal_robot.yaml first)
sensitivity:       # the details the literature leaves open, each changed alone (chosen with the defaults)
  - {phase_length: 0.5}
  - {phase_length: 2.0}
  - {jitter: 0.0}
  - {jitter: 0.4}
  - {blank_steps: false}
  - {hidden: 12}
