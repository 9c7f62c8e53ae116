"""The checker's rules, one module a topic; importing this package registers them."""

from . import addon, bmtr, names, properties, skeleton, structure, times, transforms  # noqa: F401 (registers)
from .base import COUNTERS, IMPLEMENTATIONS, Context, Finding, counter, rule

__all__ = ["COUNTERS", "IMPLEMENTATIONS", "Context", "Finding", "counter", "rule"]
