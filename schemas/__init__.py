"""The YAML schemas, shipped as the package data ``rtmschema.schemas``.

This folder stays at the repository's top level (``schemas/``) and is mapped
into the package by ``package-dir`` in pyproject.toml; this file makes the
mapping work in editable installs too.
"""
