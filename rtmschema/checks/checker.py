"""The :class:`Checker`: every deviation of one file, as diagnostics
(:func:`rtmschema.check`, in :mod:`.tree`, also takes folders).

The bytes are decoded as far as they go (:func:`rtmschema.codec.decode`), then
every selected rule runs on what could be read. A rule's slug, severity and
parameters come from the schema; the functions in :mod:`rtmschema.checks.rules` only
find.
"""

from __future__ import annotations

from collections.abc import Iterable
from operator import attrgetter
from typing import TYPE_CHECKING, NamedTuple

from . import rules as _rules
from ..animation import paused_gc
from ..codec import decode
from .diagnostics import Counted, Diagnostic, Severity
from ..errors import render_path
from ..fileio import Source, read_source
from ..limits import Limits, checked_limits
from ..schema import rule_specs
from ..schema.settings import selector_codes

if TYPE_CHECKING:
    import os

    from ..skeleton import Skeleton

Codes = str | Iterable[str] | None
_BY_PLACE = attrgetter("offset", "code")


class Selection(NamedTuple):
    """One level of rule choice (the configuration file's, then the command line's), as
    ruff's: ``select`` (None: keep the level before's choice) replaces it, ``extend_select``
    adds, ``ignore`` removes. Entries are selectors: ``ALL``, codes, code prefixes, slugs."""

    select: Codes = None
    extend_select: Codes = None
    ignore: Codes = None


def listed(codes: Codes, what: str) -> list[str] | None:
    """The selectors of ``codes`` (a comma-separated str or an iterable of them) as a
    list, None kept: a generator is then read by every step that reads a selection
    (it would give its codes to the first only, and the rest would select nothing)."""
    if codes is None:
        return None
    try:
        found = codes.split(",") if isinstance(codes, str) else list(codes)
    except TypeError:  # not iterable
        found = [codes]  # type: ignore[list-item]
    odd = [code for code in found if not isinstance(code, str)]
    if odd:
        raise TypeError(f"{what}: expected codes, prefixes or slugs as str, got {odd[0]!r}")
    return [code.strip() for code in found if code.strip()]


def _selectors(codes: Codes, what: str) -> list[tuple[int, frozenset[str]]]:
    try:
        return [selector_codes(code) for code in listed(codes, what) or ()]
    except ValueError as exc:
        raise ValueError(f"{what}: {exc}") from None


def resolve_codes(levels: Iterable[Selection]) -> list[str]:
    """The rule codes left on after the levels in order, starting from every rule. Within
    a level the more specific selector wins (a code over a prefix over ``ALL``), and
    ``ignore`` on a tie."""
    known = sorted(rule_specs())
    on = set(known)
    for level in levels:
        entries = [(sel, True) for sel in _selectors(level.select, "select")]
        entries += [(sel, True) for sel in _selectors(level.extend_select, "extend-select")]
        entries += [(sel, False) for sel in _selectors(level.ignore, "ignore")]
        updates: dict[str, bool] = {}
        for (_, codes), enable in sorted(entries, key=lambda e: (e[0][0], e[1] is False)):
            updates.update(dict.fromkeys(codes, enable))
        if level.select is not None:
            on = {code for code, enable in updates.items() if enable}
        else:
            on |= {code for code, enable in updates.items() if enable}
            on -= {code for code, enable in updates.items() if not enable}
    return [code for code in known if code in on]


def select_codes(select: Codes = None, ignore: Codes = None) -> list[str]:
    """The rule codes that ``select`` and ``ignore`` leave on, as ruff does:
    codes, prefixes (``"RTM1"`` is every RTM1xx), slugs or ``"ALL"``, comma-separated
    or a list; for each code the longest matching entry wins, ``ignore`` on a tie.
    ``select=None`` selects every rule."""
    return resolve_codes([Selection(select, None, ignore)])


def skeleton_only(select: Codes) -> list[str]:
    """Why each ``select`` entry whose every rule needs a skeleton (RTM4xx) would
    check nothing without one: a file is then reported clean of rules never run."""
    specs = rule_specs()
    entries = listed(select, "select") or []
    found = []
    for entry, (_, codes) in zip(entries, _selectors(entries, "select")):
        chosen = [specs[code] for code in sorted(codes)]
        if all(spec.needs_skeleton for spec in chosen):
            found.append(f"select: {entry} checks bones against a skeleton "
                         f"({', '.join(s.code for s in chosen)}): give one "
                         "(skeleton=, --skeleton NAME|model.cfg[:Class])")
    return found


class Checker:
    """Checks files with one choice of rules and skeleton (picklable, for worker
    processes). ``skeleton`` is a :class:`~rtmschema.Skeleton` or a spec
    :meth:`Skeleton.resolve` understands (a builtin name, ``model.cfg[:Class]``).
    ``limits`` bound what one file may make it read and allocate
    (:class:`~rtmschema.limits.Limits`; default :data:`rtmschema.limits.DEFAULT`)."""

    def __init__(self, *, skeleton: Skeleton | str | os.PathLike[str] | None = None, select: Codes = None,
                 ignore: Codes = None, limits: Limits | None = None) -> None:
        if skeleton is not None:
            from ..skeleton import Skeleton
            skeleton = Skeleton.resolve(skeleton)
        self.skeleton = skeleton
        self.limits = checked_limits(limits)
        metadata = rule_specs()
        # The rules on one file; those on a tree (configs, scope "addon") run in checks.tree.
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
        """Every finding on ``source``, sorted by offset."""
        return self.run(source)[0]

    @paused_gc()
    def run(self, source: Source, counted: frozenset[str] = frozenset()
            ) -> tuple[list[Diagnostic], list[Counted]]:
        """The findings on ``source``, sorted by offset, but those of the rules in
        ``counted``: how many of them each rule found (none where it found none)."""
        data = read_source(source, self.limits.file_bytes)
        # a BMTR file is converted through the skeleton
        decoded = decode(data, self.skeleton, limits=self.limits)
        ctx = _rules.Context(decoded, data, self.skeleton)
        found, numbers = [], []
        span_of, add = decoded.span_of, found.append  # a file may have thousands of findings
        for code, implementation, slug, severity, params, fix in self._rules:
            if code in counted:
                count = _rules.COUNTERS.get(code)
                n = count(ctx, params) if count else sum(1 for _ in implementation(ctx, params))
                if n:
                    numbers.append(Counted(code, severity, fix, n))
                continue
            for finding in implementation(ctx, params):
                parts = finding.parts
                offset, length = span_of(parts, finding.offset)
                add(Diagnostic(code, slug, severity, finding.message, render_path(parts), offset,
                               parts, length=length, fix=fix))
        found.sort(key=_BY_PLACE)
        return found, numbers
