"""rtmschema: a schema-driven codec and validator for RTM animation files.

The public names load on first use, so that ``from rtmschema.grammar import
RtmFile`` pulls in construct and nothing else (no numpy, no yaml).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

# public name -> the module that defines it
_EXPORTS = {
    "Animation": "animation",
    "Property": "animation",
    "check": "checker",
    "Diagnostic": "diagnostics",
    "Severity": "diagnostics",
    "decode": "codec",
    "dump": "codec",
    "dumps": "codec",
    "load": "codec",
    "loads": "codec",
    "DecodeError": "errors",
    "RtmError": "errors",
    "Skeleton": "skeleton",
    "SkeletonError": "skeleton",
    "ConfigError": "modelcfg",
    "TextError": "textschema",
    "from_text": "text",
    "to_text": "text",
    "generate": "fuzz",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from .animation import Animation, Property
    from .checker import check
    from .codec import decode, dump, dumps, load, loads
    from .diagnostics import Diagnostic, Severity
    from .errors import DecodeError, RtmError
    from .fuzz import generate
    from .modelcfg import ConfigError
    from .skeleton import Skeleton, SkeletonError
    from .text import from_text, to_text
    from .textschema import TextError


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'rtmschema' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
