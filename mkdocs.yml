# The documentation site: `pip install -e ".[docs]" && mkdocs build --strict` (the default
# test suite builds it: tests/test_docs.py); `mkdocs serve` to read it locally.
site_name: aspjax
site_description: Artificial synaptic plasticity and batched Pavlovian-conditioning robot experiments in JAX + MuJoCo MJX
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - docs/site_hooks.py
exclude_docs: |
  site_hooks.py
validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
plugins:
  - search
  - mkdocs-jupyter:
      execute: false
      include: ["tutorial.ipynb"]
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
nav:
  - Home: index.md
  - Using aspjax: usage.md
  - Tutorial: tutorial.ipynb
  - Modelling choices: modelling.md
  - Metrics and verdicts: metrics.md
  - Reproducibility: reproducibility.md
  - Regenerating the results: regenerate.md
  - Speed: speed.md
  - Studies:
      - Robustness: robustness.md
      - Rules: rules.md
      - Sensitivity matrix: tune.md
      - Conditioning phenomena: paradigms.md
      - Extinction: extinction.md
  - API reference:
      - aspjax.plasticity: api/plasticity.md
      - aspjax.sim: api/sim.md
      - aspjax.trial and aspjax.rollout: api/trial.md
      - aspjax.sweep: api/sweep.md
      - aspjax.paradigms: api/paradigms.md
      - The config schema: api/config.md
  - Where each concept lives: layout.md
  - Regenerations: regenerations/index.md
