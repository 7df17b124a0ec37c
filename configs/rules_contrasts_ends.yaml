# The contest's second family (docs/rules.md): each rule at both ends of its calibration's
# flat set (the rates whose interval overlaps the chosen one's: the curve cannot tell them
# apart) against ASP at its chosen rate, so that a reader sees whether a rule's contrast
# with ASP depends on where in its flat set the rate was picked. Written from
# sweeps/rules_calibration/calibration.csv before the contest's results were read; read like
# configs/rules_contrasts.yaml, with the same bounds, as a family of its own.
bounds: {contact_time_s: 20, explored_area_m2: 20, confined: 10, dead_end_time_s: 20,
  collisions: 20, path_length_m: 20}
contrasts:
  - {other: asp@1, base: asp@2, reads: the flat set's low end}
  - {other: asp table1_mirrored@0.1, base: asp@2, reads: the flat set's low end}
  - {other: asp table1_mirrored@2, base: asp@2, reads: the flat set's high end}
  - {other: asp table1_shuffled@0.03, base: asp@2, reads: the flat set's low end}
  - {other: asp table1_shuffled@2, base: asp@2, reads: the flat set's high end}
  - {other: asp_touch_target@0.003, base: asp@2, reads: the flat set's low end}
  - {other: hebbian@0.003, base: asp@2, reads: the flat set's low end}
  - {other: hebbian@2, base: asp@2, reads: the flat set's high end}
  - {other: ico@1, base: asp@2, reads: the flat set's low end}
  - {other: rescorla_wagner@0.001, base: asp@2, reads: the flat set's low end}
  - {other: rescorla_wagner@2, base: asp@2, reads: the flat set's high end}
  - {other: rescorla_wagner_s@0.3, base: asp@2, reads: the flat set's low end}
  - {other: rescorla_wagner_touch@0.03, base: asp@2, reads: the flat set's low end}
  - {other: three_factor@0.01, base: asp@2, reads: the flat set's low end}
  - {other: three_factor@30, base: asp@2, reads: the flat set's high end}
