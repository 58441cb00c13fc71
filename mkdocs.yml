# The API reference (Python and C): `mkdocs build --strict` (CI, warnings are errors).
# Python: mkdocstrings from the docstrings; C: docs/api/c.md, written from foptsmc.h by
# the hook docs/c_api.py before each build.  Everything else in docs/ is read as is.
site_name: foptsmc API reference
docs_dir: docs/api
site_dir: build/site
strict: true
hooks:
  - docs/c_api.py
nav:
  - Overview: index.md
  - Python API: python.md
  - C API: c.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [bindings]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            show_submodules: false
            members_order: source
            filters: ["!^_"]
