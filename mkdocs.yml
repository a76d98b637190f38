# The documentation site: `pip install -e '.[docs]'`, then `mkdocs serve` (or
# `mkdocs build --strict`, as .ci/run does). Nothing is fetched from the network,
# at build or view time: no web fonts, no external scripts or styles.
site_name: Unsteady Frames
site_description: Kinematics through moving, rotating reference frames, as a REST service and a Python library.
docs_dir: docs
strict: true

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

# The core API reference's pages are generated at build time from the package tree.
hooks:
  - docs/hooks/reference_pages.py
exclude_docs: |
  /hooks/

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            extensions:
              - docs/hooks/sphinx_roles.py:SphinxRoles
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.details

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - User guide:
      - Requests and endpoints: guide/requests.md
      - Frames: guide/frames.md
      - Data files and samples: guide/data-files.md
      - Answers: guide/answers.md
      - The response's series: fields.md
      - Uncertainty bands: guide/uncertainty.md
      - Figures: guide/figures.md
      - Errors: guide/errors.md
      - Settings: guide/settings.md
      - Resource limits: guide/limits.md
      - Deployment: guide/deployment.md
      - "From Python: the client": guide/client.md
      - Command line: guide/command-line.md
      - "Batch work: every core, or a cluster": guide/batch.md
      - The course report's errors: guide/published.md
      - "Errata: the report's method as published": errata.md
      - Figures of the report's example: figures/README.md
  - Core as a library: library.md
  - "Flight logs: the core's readers": logs.md
  - Core API reference: []
  - Benchmarks: benchmarks.md
  - Development: development.md
