# The documentation site: `mkdocs build --strict` (run by `make test`) or `mkdocs serve` to read it
# locally. The CLI and config reference pages are generated from the code by docs/hooks/reference.py;
# the Python API pages by mkdocstrings; the benchmarks page includes bench/RESULTS.md as it is.
site_name: rollwright
site_description: Web-agent training data at scale on Ray, judged by constraint satisfaction, distilled into a LoRA student.
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/reference.py
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.highlight
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            show_submodules: false
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            heading_level: 2
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Quickstart: quickstart.md
  - Your first hour: tutorial.md
  - Concepts:
      - concepts/index.md
      - The pipeline: concepts/pipeline.md
      - CSR and SR: concepts/csr.md
      - Curation: concepts/curation.md
      - Records and the run folder: concepts/records.md
      - Exactly once: concepts/exactly-once.md
      - The code's shape: concepts/design.md
  - Guides:
      - guides/index.md
      - A laptop run: guides/laptop.md
      - Your own teacher: guides/teacher.md
      - Your own tasks: guides/tasks.md
      - Judging with an LLM: guides/judging.md
      - Training and serving a student: guides/student.md
      - A cluster job: guides/cluster.md
      - Deploying: guides/deploy.md
      - Planning a large collection: guides/planning.md
      - A 150k collection: guides/large-collection.md
      - Object storage and spilling: guides/object-storage.md
      - The live web: guides/live-web.md
      - Politeness and bot checks: guides/politeness.md
  - Reference:
      - reference/index.md
      - CLI: reference/cli.md
      - Config file: reference/config.md
      - What is built and what is not: reference/status.md
      - Python API:
          - webenv: reference/api/webenv.md
          - policies: reference/api/policies.md
          - judge: reference/api/judge.md
          - rollwright.schema: reference/api/schema.md
  - Benchmarks:
      - benchmarks/index.md
      - Results: benchmarks/results.md
  - Troubleshooting: troubleshooting.md
