"""``rtmschema.check``: every deviation of one file, as diagnostics.

The bytes are decoded as far as they go (:func:`rtmschema.codec.decode`), then
every selected rule runs on what could be read. A rule's slug, severity and
parameters come from the schema; the functions in :mod:`rtmschema.checks.rules` only
find.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import TYPE_CHECKING

from . import rules as _rules
from ..codec import decode
from .diagnostics import Diagnostic, Severity
from ..errors import render_path
from ..fileio import Source, read_source
from ..limits import DEFAULT as DEFAULT_LIMITS, Limits
from ..schema import rule_specs

if TYPE_CHECKING:
    from ..skeleton import Skeleton

Codes = str | Iterable[str] | None


def _prefixes(codes: Codes, known: Iterable[str], what: str) -> list[str]:
    if codes is None:
        return []
    if isinstance(codes, str):
        codes = codes.split(",")
    prefixes = [code.strip().upper() for code in codes if code.strip()]
    for prefix in prefixes:
        if not any(code.startswith(prefix) for code in known):
            raise ValueError(f"{what}: {prefix!r} is no rule code or prefix of one "
                             f"(codes look like RTM101; RTM1 selects RTM1xx)")
    return prefixes


def select_codes(select: Codes = None, ignore: Codes = None) -> list[str]:
    """The rule codes that ``select`` and ``ignore`` leave on, as ruff does:
    codes or prefixes (``"RTM1"`` is every RTM1xx), comma-separated or a list;
    for each code the longest matching entry wins, ``ignore`` on a tie.
    ``select=None`` selects every rule."""
    known = sorted(rule_specs())
    chosen = _prefixes(select, known, "select") if select is not None else [""]
    dropped = _prefixes(ignore, known, "ignore")

    def best(code: str, prefixes: list[str]) -> int:
        return max((len(p) for p in prefixes if code.startswith(p)), default=-1)

    return [code for code in known if best(code, chosen) > best(code, dropped)]


def skeleton_only(select: Codes) -> list[str]:
    """Why each ``select`` entry whose every rule needs a skeleton (RTM4xx) would
    check nothing without one: a file is then reported clean of rules never run."""
    specs = rule_specs()
    found = []
    for prefix in _prefixes(select, sorted(specs), "select"):
        chosen = [spec for code, spec in specs.items() if code.startswith(prefix)]
        if all(spec.needs_skeleton for spec in chosen):
            found.append(f"select: {prefix} checks bones against a skeleton "
                         f"({', '.join(s.code for s in chosen)}): give one "
                         "(skeleton=, --skeleton NAME|model.cfg[:Class])")
    return found


class Checker:
    """Checks files with one choice of rules and skeleton (picklable, for worker
    processes). ``skeleton`` is a :class:`~rtmschema.Skeleton` or a spec
    :meth:`Skeleton.resolve` understands (a builtin name, ``model.cfg[:Class]``).
    ``limits`` bound what one file may make it read and allocate
    (:class:`~rtmschema.limits.Limits`; default :data:`rtmschema.limits.DEFAULT`)."""

    def __init__(self, *, skeleton: Skeleton | str | None = None, select: Codes = None,
                 ignore: Codes = None, limits: Limits | None = None) -> None:
        if skeleton is not None:
            from ..skeleton import Skeleton
            skeleton = Skeleton.resolve(skeleton)
        self.skeleton = skeleton
        self.limits = limits or DEFAULT_LIMITS
        metadata = rule_specs()
        # The rules on one file; those on a tree (configs, scope "addon") run in checks.addon.
        self.codes = [c for c in select_codes(select, ignore) if metadata[c].scope != "addon"]
        # What each selected rule needs, worked out once rather than for every file.
        self._rules = [
            (code, _rules.IMPLEMENTATIONS[code], metadata[code].slug,
             Severity.parse(metadata[code].severity),
             {name: p.default for name, p in metadata[code].parameters.items()})
            for code in self.codes
        ]

    def __call__(self, source: Source) -> list[Diagnostic]:
        data = read_source(source, self.limits.file_bytes)
        # a BMTR file is converted through the skeleton
        decoded = decode(data, self.skeleton, limits=self.limits)
        ctx = _rules.Context(decoded, data, self.skeleton)
        found = []
        for code, implementation, slug, severity, params in self._rules:
            for finding in implementation(ctx, params):
                offset = finding.offset
                if offset is None:
                    offset = decoded.offset_of(finding.parts)
                found.append(Diagnostic(code, slug, severity, finding.message,
                                        render_path(finding.parts), offset, finding.parts))
        found.sort(key=lambda d: (d.offset, d.code))
        return found


def check(source: Source, *, skeleton: Skeleton | str | None = None, select: Codes = None,
          ignore: Codes = None, limits: Limits | None = None) -> list[Diagnostic]:
    """Every finding on ``source`` (a path, a binary file object or bytes),
    sorted by offset; ``[]`` for a clean file. Bad bytes never raise: a fault
    is reported as RTM001..RTM003 and what was read before it is checked too.
    Skeleton rules (RTM4xx) run only with a ``skeleton``: selecting only them
    without one, on a file, is a ValueError. A file larger than
    ``limits.file_bytes`` raises :class:`~rtmschema.fileio.FileTooLargeError`
    before it is read.

    A folder is checked as ``rtmschema check FOLDER`` does: its animations, and the
    configs of the addons in it (RTM7xx; each animation against the skeletons the
    configs choose, unless ``skeleton`` is given). Every finding then has its ``file``."""
    if isinstance(source, (str, os.PathLike)) and os.path.isdir(source):
        from .addon import check_tree, diagnostics

        return list(diagnostics(check_tree([source], skeleton=skeleton, select=select,
                                           ignore=ignore, limits=limits)))
    if skeleton is None and skeleton_only(select):
        raise ValueError(skeleton_only(select)[0])
    return Checker(skeleton=skeleton, select=select, ignore=ignore, limits=limits)(source)
