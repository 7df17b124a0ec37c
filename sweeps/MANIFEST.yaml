# Every committed result folder under sweeps/ and the commands that make it, in the order
# they run: a folder comes after every folder its commands read (rules_calibration before
# rules, paradigms_robot before paradigms). `aspjax-regenerate` runs them, each command as
# written, from a workspace whose configs/ is the repository's and whose sweeps/ starts
# empty, so that a command's relative paths (sweeps/rules, the battery's
# robot: sweeps/paradigms_robot) read the folders made before it in the same regeneration.
# `--check` compares the workspace with the committed folders, `--apply` also replaces them
# (docs/regenerate.md).
folders:
  # first: every claims report measures its design's coverage on sweeps/paper_starts
  # (aspjax/reports/coverage.py; those folders say so with reads:), which measures its own
  paper_starts_pilot:
    - aspjax-sweep configs/paper_starts_pilot.yaml
  paper_starts:
    - aspjax-sweep configs/paper_starts.yaml
  paper:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/paper.yaml
  paper_corridor:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/paper_corridor.yaml
  paper_dynamic:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/paper_dynamic.yaml
  paper_unpaired:
    - aspjax-sweep configs/paper_unpaired.yaml
  dissociation:
    - aspjax-sweep configs/dissociation.yaml
  bell:
    - aspjax-sweep configs/bell.yaml
  bell_unpaired:
    - aspjax-sweep configs/bell_unpaired.yaml
  rules_calibration:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/rules_calibration.yaml
      - python -m aspjax.commands.calibrate sweeps/rules_calibration
  rules:
    reads: [paper_starts]  # its claims' coverage is measured on it; its grids and family come from rules_calibration through the configs (tests/test_contest.py)
    commands:
      - aspjax-sweep configs/rules.yaml
      - python -m aspjax.commands.contrast sweeps/rules --family configs/rules_contrasts.yaml --out sweeps/rules/contrasts.md
      - python -m aspjax.commands.contrast sweeps/rules --family configs/rules_contrasts_ends.yaml --out sweeps/rules/contrasts_flat_ends.md
  paradigms_robot:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/paradigms_robot.yaml
  reversal_robot:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/reversal_robot.yaml
  paradigms:
    reads: [paradigms_robot, reversal_robot]  # configs/paradigms.yaml's robot: and reversal: folders
    commands:
      - aspjax-paradigms configs/paradigms.yaml
  tune:
    - aspjax-tune configs/tune_sensitivity.yaml
  robustness:
    reads: [paper_starts]  # its claims' coverage is measured on it (aspjax/reports/coverage.py)
    commands:
      - aspjax-sweep configs/robustness.yaml
