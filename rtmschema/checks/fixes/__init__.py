"""The fixes of ``rtmschema check --fix``, one module a topic beside the rules;
importing this package registers them. Which rules have a fix, and how safe it
is, is the schema's (``fix``, ``fix-doc``, ``fixed``); the code only mends."""

from . import names, properties, skeleton, times, transforms  # noqa: F401 (registers)
from .base import FIXES, FixFunc, fix

__all__ = ["FIXES", "FixFunc", "fix"]
