# The contest's contrasts as one family (docs/rules.md, "How a contrast is read"), written
# from sweeps/rules_calibration/calibration.csv before the contest ran: every rule at its
# calibrated rate against ASP at its own; each ablation against its parent at its own rate
# and at the parent's (one rate); touch gating and the S mask along the delta rules. Read by
# python -m aspjax.commands.contrast sweeps/rules --family configs/rules_contrasts.yaml
# --out sweeps/rules/contrasts.md: simultaneous 95 % intervals (the bootstrap's max
# statistic over every cell), each verdict against its smallest effect of interest below.
# bounds: the smallest effect of interest, % change of the mean (confined: percentage points).
bounds: {contact_time_s: 20, explored_area_m2: 20, confined: 10, dead_end_time_s: 20,
  collisions: 20, path_length_m: 20}
contrasts:
  - {other: ico@10, base: asp@2}
  - {other: three_factor@3, base: asp@2}
  - {other: rescorla_wagner@1, base: asp@2}
  - {other: rescorla_wagner_touch@1, base: asp@2}
  - {other: rescorla_wagner_s@2, base: asp@2}
  - {other: hebbian@0.03, base: asp@2}
  - {other: asp_touch_target@1, base: asp@2, reads: 'the target, each at its own rate'}
  - {other: asp_touch_target@2, base: asp@2, reads: 'the target, at ASP''s rate'}
  - {other: asp table1_mirrored@1, base: asp@2, reads: 'Table 1 mirrored, each at its own rate'}
  - {other: asp table1_mirrored@2, base: asp@2, reads: 'Table 1 mirrored, at ASP''s rate'}
  - {other: asp table1_shuffled@0.3, base: asp@2, reads: 'Table 1 shuffled, each at its own rate'}
  - {other: asp table1_shuffled@2, base: asp@2, reads: 'Table 1 shuffled, at ASP''s rate'}
  - {other: rescorla_wagner_touch@1, base: rescorla_wagner@1, reads: 'touch gating, at one rate, both rules'' calibrated one'}
  - {other: rescorla_wagner_s@2, base: rescorla_wagner_touch@1, reads: 'the S mask, each at its own rate'}
  - {other: rescorla_wagner_s@1, base: rescorla_wagner_touch@1, reads: 'the S mask, at the touch-gated rule''s rate'}
