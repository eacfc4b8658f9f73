"""The build code of the rodrigues site: figures, MkDocs hooks, notebooks, PDFs, benchmarks.

Installed into the project's environment by ``make env`` (a uv workspace member, editable), so
every module imports the others by ordinary imports from this one root. The files listed under
``hooks:`` in ``mkdocs.yml`` (``scripts/hooks/*.py``) are thin entry points into
:mod:`rodrigues_site.hooks`. The library, :mod:`rodrigues`, never imports anything here.
"""
