site_name: Trajectory workbench
site_description: NBODY and MAESTRO re-implemented, with a plugin registry, a terminal UI, a batch CLI and a Python API
docs_dir: docs
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - docs/hooks.py
exclude_docs: |
  hooks.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
nav:
  - Home: index.md
  - User guide:
      - Installation: guide/install.md
      - A tour of the examples: guide/tour.md
      - The command line: guide/cli.md
      - The terminal UI: guide/tui.md
      - Batch runs and Dask: guide/batch-dask.md
      - Scripting (Python API): guide/scripting.md
  - Reference:
      - Case files: reference/case.md
      - Quantities: reference/quantities.md
      - Results contract: reference/results.md
      - Python API: reference/api.md
      - Astrodynamics building blocks: reference/astro.md
  - Plugin author's guide: plugins.md
  - From NBODY and MAESTRO:
      - NBODY inputs and COMMON: mapping/nbody.md
      - MAESTRO inputs: mapping/maestro.md
