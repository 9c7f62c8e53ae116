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


class Checker:
    """Checks files with one choice of rules and skeleton (picklable, for worker
    processes). ``skeleton`` is a :class:`~rtmschema.Skeleton` or a spec
    :meth:`Skeleton.resolve` understands (a builtin name, ``model.cfg[:Class]``)."""

    def __init__(self, *, skeleton: Skeleton | str | None = None, select: Codes = None,
                 ignore: Codes = None) -> None:
        if skeleton is not None:
            from ..skeleton import Skeleton
            skeleton = Skeleton.resolve(skeleton)
        self.skeleton = skeleton
        metadata = rule_specs()
        # The rules on one file; those on a tree (configs, scope "addon") run in checks.addon.
        self.codes = [c for c in select_codes(select, ignore) if metadata[c].scope != "addon"]
        # What each selected rule needs, worked out once rather than for every file.
        self._rules = [
            (code, _rules.IMPLEMENTATIONS[code], metadata[code].slug,
             Severity.parse(metadata[code].severity),
             {name: p.default for name, p in metadata[code].parameters.items()},
             metadata[code].fix and metadata[code].fix.safety)
            for code in self.codes
        ]

    def __call__(self, source: Source) -> list[Diagnostic]:
        data = read_source(source)
        decoded = decode(data, self.skeleton)  # a BMTR file is converted through it
        ctx = _rules.Context(decoded, data, self.skeleton)
        found = []
        for code, implementation, slug, severity, params, fix in self._rules:
            for finding in implementation(ctx, params):
                offset = finding.offset
                if offset is None:
                    offset = decoded.offset_of(finding.parts)
                found.append(Diagnostic(code, slug, severity, finding.message,
                                        render_path(finding.parts), offset, finding.parts,
                                        fix=fix))
        found.sort(key=lambda d: (d.offset, d.code))
        return found


def check(source: Source, *, skeleton: Skeleton | str | None = None, select: Codes = None,
          ignore: Codes = None) -> list[Diagnostic]:
    """Every finding on ``source`` (a path, a binary file object or bytes),
    sorted by offset; ``[]`` for a clean file. Bad bytes never raise: a fault
    is reported as RTM001..RTM003 and what was read before it is checked too.
    Skeleton rules (RTM4xx) run only with a ``skeleton``.

    A folder is checked as ``rtmschema check FOLDER`` does: its animations, and the
    configs of the addons in it (RTM7xx; each animation against the skeletons the
    configs choose, unless ``skeleton`` is given). Every finding then has its ``file``."""
    if isinstance(source, (str, os.PathLike)) and os.path.isdir(source):
        from .addon import check_tree, diagnostics

        return list(diagnostics(check_tree([source], skeleton=skeleton, select=select,
                                           ignore=ignore)))
    return Checker(skeleton=skeleton, select=select, ignore=ignore)(source)
