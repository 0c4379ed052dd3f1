# The documentation site: `mkdocs build --strict` (the docs extra installs it; .ci/run builds it).
site_name: Pantograph damper workbench
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  font: false  # no web fonts: the site builds and reads offline
nav:
  - Home: README.md
  - Getting started: getting-started.md
  - What the shipped studies find: findings.md
  - Study kinds:
      - studies/characteristic.md
      - studies/sensitivity.md
      - studies/optimize.md
      - studies/calibrate.md
      - studies/ce_identification.md
      - studies/pantograph_compare.md
      - studies/en50318_validation.md
  - Your own damper:
      - own-damper.md
      - design-file.md
      - installation-file.md
      - bench-data.md
  - The model:
      - damper-model.md
      - pantograph.md
      - en50318-reference.md
  - API reference: api.md
  - Benchmarks: benchmarks.md
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: numpy
            show_source: false
            show_signature_annotations: true
            separate_signature: true
