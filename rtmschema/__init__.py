"""rtmschema: a schema-driven codec and validator for RTM animation files.

The public names load on first use, so that ``from rtmschema.grammar import
RtmFile`` pulls in construct and nothing else (no numpy, no yaml).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# public name -> the module that defines it
_EXPORTS = {
    "Animation": "animation",
    "Property": "animation",
    "check": "checks.tree",
    "Diagnostic": "checks.diagnostics",
    "Severity": "checks.diagnostics",
    "decode": "codec",
    "dump": "codec",
    "dumps": "codec",
    "load": "codec",
    "loads": "codec",
    "DecodeError": "errors",
    "RtmError": "errors",
    "Skeleton": "skeleton",
    "SkeletonError": "skeleton",
    "ConfigError": "config.modelcfg",
    "TextError": "text.reader",
    "from_text": "text.form",
    "to_text": "text.form",
    "generate": "fuzz.generator",
    "pose_figure": "view.draw",
    "curves_figure": "view.draw",
}

__all__ = sorted(_EXPORTS)

if TYPE_CHECKING:
    from .animation import Animation, Property
    from .checks.tree import check
    from .codec import decode, dump, dumps, load, loads
    from .checks.diagnostics import Diagnostic, Severity
    from .errors import DecodeError, RtmError
    from .fuzz.generator import generate
    from .config.modelcfg import ConfigError
    from .skeleton import Skeleton, SkeletonError
    from .text.form import from_text, to_text
    from .text.reader import TextError
    from .view.draw import curves_figure, pose_figure


def _version() -> str:
    # Looked up on first use: importlib.metadata takes longer to import than the
    # command line's own start, and `python -m rtmschema` imports this module first.
    from importlib import metadata

    try:
        return metadata.version("rtmschema")
    except metadata.PackageNotFoundError:  # run from a source tree that was never installed
        return "0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":
        globals()[name] = _version()
        return globals()[name]
    if name not in _EXPORTS:
        raise AttributeError(f"module 'rtmschema' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
