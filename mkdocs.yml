# The API reference and the guides: `mkdocs build --strict` (scripts/test.sh) or `mkdocs serve`.
site_name: fault_tolerant_design
site_description: Kinematic design of optimally fault-tolerant redundant manipulators, on Pinocchio.
docs_dir: docs
site_dir: site
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/rst_roles.py

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - toc.follow

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            members_order: source
            heading_level: 2
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
            show_if_no_docstring: false
            merge_init_into_class: true

nav:
  - Home: index.md
  - Guides:
      - Core: core.md
      - DH and URDF: dh.md
      - 7R design: design7r.md
      - Engine: engine.md
      - Manifolds: manifolds.md
      - Positioning arms: positioning.md
      - Volumes: volumes.md
      - Maps: maps.md
      - Design search: optimize.md
      - Execution: execution.md
      - Viewer: viewer.md
      - Reproduce: reproduce.md
      - Architecture: architecture.md
      - Errata: errata.md
  - API reference:
      - Facade: api/facade.md
      - Leaf utilities: api/utilities.md
      - execution: api/execution.md
      - core: api/core.md
      - design: api/design.md
      - engine: api/engine.md
      - analysis: api/analysis.md
      - analysis.selfmotion: api/analysis-selfmotion.md
      - analysis.planar: api/analysis-planar.md
      - analysis.workspace: api/analysis-workspace.md
      - analysis.volumes: api/analysis-volumes.md
      - analysis.maps: api/analysis-maps.md
      - analysis.design_search: api/analysis-design-search.md
      - viewer: api/viewer.md
      - report: api/report.md
      - cli: api/cli.md
