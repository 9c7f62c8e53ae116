"""The checker's rules, one module a topic; importing this package registers them."""

from . import addon, bmtr, names, properties, skeleton, structure, times, transforms  # noqa: F401 (registers)
from .base import IMPLEMENTATIONS, Context, Finding, rule

__all__ = ["IMPLEMENTATIONS", "Context", "Finding", "rule"]
