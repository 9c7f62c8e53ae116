"""Fuzz inputs from the schemas: valid, rule-breaking and damaged files with a manifest of
their outcomes (:func:`generate`), and the invariants every input must keep (:mod:`.invariants`)."""

from .generator import DEFAULT_COUNT, generate

__all__ = ["DEFAULT_COUNT", "generate"]
