"""Fuzz inputs generated from the schema, with the outcome each must have.

    from rtmschema.fuzz import generate
    manifest = generate("out/fuzz", count=300, seed=1)   # or: rtmschema fuzz -o out/fuzz

writes ``count`` files and ``manifest.json``. Three kinds, in turn:

- ``valid``: drawn from the schema's value domains (counts, name lengths and
  charsets, frame-time conventions, realistic rotations, axis-aligned ones with
  -0.0 and subnormals, tiny and huge translations, with and without
  properties): :mod:`rtmschema.fuzz.draw`; every fourth one a BMTR file
  (``-valid-bmtr``: skeleton bones, unit quaternions, versions 3/4/5, raw and
  LZO1X arrays, keystones): :mod:`rtmschema.fuzz.draw_bmtr`;
- ``rule``: each rule's schema fail example, moved and varied with the seed,
  every rule of both schemas in turn: plain ones by :mod:`rtmschema.fuzz.variants`,
  BMTR ones (RTM6xx) by :mod:`rtmschema.fuzz.variants_bmtr`;
- ``damage``: a valid file truncated at or inside a field, with a lying count
  (nFrames, nBones, mdat.nProperties: 0, 1, off by one, 2^31-1, 2^32-1), a
  flipped bit, inserted or removed bytes, a wrong signature or appended bytes
  (:mod:`rtmschema.fuzz.damage`); a valid BMTR file truncated at or inside a field,
  or with nFrames, NoOfBones or nKeystones beyond what the bytes left hold
  (``-damage-bmtr-...``, :mod:`rtmschema.fuzz.damage_bmtr`).

File ``i`` depends only on ``seed`` and ``i``: the same seed gives the same
bytes, and a larger ``count`` adds files after the same ones.

A run writes over or removes only files an earlier run wrote. In a folder an
earlier run wrote (its ``manifest.json`` says so) the files that manifest lists, as written
(``files``) or as pending (a run cut short's), are replaced by new ones (a hard
link elsewhere keeps its bytes) or, those this run does not write, removed. Before
it writes a file, a run lists as pending every name it will write and the earlier
run's files it has yet to replace or remove; once all are written and those
removed, the manifest lists its files and nothing pending. Refused
(:class:`FileExistsError`) before a file is written: a file named as a generated
one (``NNNN-kind...rtm``, in any letter case) that no fuzz manifest here lists, a
``manifest.json`` that is not a fuzz manifest, and anything but a regular file
under such a name. One run at a time writes a folder: another at once is refused
(:class:`BlockingIOError`).

The manifest (JSON, ``"format": "rtmschema-fuzz-manifest"``, ``"version": 1``)
holds ``seed``, ``count``, ``rules`` (code -> ``slug``, ``severity``),
``pending`` (file names, above; ``[]`` once a run is complete) and ``files``, one
entry a file::

    {"file": "0001-rule-RTM101.rtm", "kind": "rule",
     "expect": {"codes": [{"code": "RTM101", "path": "frames[4].time"}]},
     "description": "..."}

``expect`` is one of:

- ``"valid"``: a reader accepts the file; a checker reports nothing at warning
  or error level (info-level notes, e.g. RTM105 for times that run (i+1)/n,
  may appear);
- ``{"codes": [{"code", "path"}, ...]}``: a reader accepts the file; a checker
  reports each of these, and nothing else at warning or error level;
- ``{"undecodable": {"code", "offset", "path"}, "also": [...], "others": "none" | "any"}``:
  a reader rejects the file; the fault is ``code`` (RTM001 signature, RTM002
  truncated, RTM003 trailing bytes; in a BMTR file RTM002, RTM602 a frame's
  bone count, RTM603 the frame-time count, RTM606 trailing bytes, RTM607
  undecodable data) at byte ``offset`` in the field at ``path``; ``also`` lists findings a checker must report besides (e.g.
  RTM208 when nFrames lies 0); with ``"others": "none"`` nothing else is
  reported at warning or error level, with ``"any"`` the damage made the
  bytes after it misread, and a checker may report anything about them.

An entry may carry ``"skeleton": [[bone, parent], ...]`` (parent ``""`` for a
root): check that file against this skeleton (the RTM4xx rules). BMTR files
(``BMTR`` signature) carry none: they are converted through OFP2_ManSkeleton,
the default. Info-level findings are never listed.
"""

from __future__ import annotations

import errno
import os
import re
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path

import numpy as np

from . import damage, damage_bmtr as bmtr_damage, draw_bmtr as bmtr_draw, variants_bmtr as bmtr_variants, draw
from ..codec import dumps
from ..fileio import atomic_write, read_regular
from .manifest import FILE_NAME as MANIFEST, KINDS, Entry, Expect, Manifest
from ..schema import Rule, file_rule_specs
from .variants import rule_file

#: The kinds in turn: two rule and two damage files for every valid one.
SCHEDULE = ("valid", "rule", "damage", "rule", "damage")
#: Every valid file of a turn divisible by this is a BMTR file.
BMTR_VALID_EVERY = 4
#: Files written by default: every rule of both schemas gets one.
DEFAULT_COUNT = 100
#: The names :func:`_file_name` gives (rule codes and damage names are letters, digits and
#: dashes): only files named so are ever written over or removed.
GENERATED = re.compile(rf"[0-9]{{4,}}-(?:{'|'.join(KINDS)})(?:-[A-Za-z0-9_-]+)?\.rtm")
#: The largest manifest.json read back (1,000,000 entries take about 300 MB).
MANIFEST_BYTES = 1 << 30


def is_bmtr(rule: Rule) -> bool:
    """Whether the rule's fail example is a BMTR file (the ``bmtr`` key)."""
    return "bmtr" in rule.examples["fail"].spec


def damage_names() -> list[str]:
    """The plain damages, then the BMTR ones, taking turns in this order."""
    return list(damage.DAMAGES) + list(bmtr_damage.DAMAGES)


def _file_name(i: int, kind: str, detail: str = "") -> str:
    return f"{i:04d}-{kind}{'-' + detail if detail else ''}.rtm"


@cache
def _turns() -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The rule codes and the damages that files of their kind take turns over."""
    return tuple(file_rule_specs()), tuple(damage_names())


def _plan(i: int) -> tuple[str, int, str]:
    """File ``i``'s kind, its turn (earlier files of its kind) and what its name ends in
    (``bmtr``, a rule code, a damage or nothing): from ``i`` alone, before its bytes."""
    kind = SCHEDULE[i % len(SCHEDULE)]
    cycles, at = divmod(i, len(SCHEDULE))
    turn = cycles * SCHEDULE.count(kind) + SCHEDULE[:at].count(kind)
    codes, damages = _turns()
    if kind == "valid":
        detail = "bmtr" if turn % BMTR_VALID_EVERY == BMTR_VALID_EVERY - 1 else ""
    else:
        detail = codes[turn % len(codes)] if kind == "rule" else damages[turn % len(damages)]
    return kind, turn, detail


def file_name(i: int) -> str:
    """The name file ``i`` is written under (a run lists it before it writes the file)."""
    kind, _, detail = _plan(i)
    return _file_name(i, kind, detail)


def _entry(i: int, seed: int) -> tuple[bytes, Entry]:
    """File ``i``: its bytes and manifest entry."""
    kind, turn, detail = _plan(i)
    name = _file_name(i, kind, detail)
    rng = np.random.default_rng([seed, i])
    if kind == "valid":
        if detail:
            made = bmtr_draw.draft(rng)
            return made.build(), Entry(name, kind, Expect(),
                                       f"drawn from the value domains: {made.describe()}")
        data = dumps(draw.animation(rng, budget=16384 if turn % 10 == 9 else 4096))
        return data, Entry(name, kind, Expect(), "drawn from the value domains")
    if kind == "rule":
        rule = file_rule_specs()[detail]
        made = (bmtr_variants.rule_file if is_bmtr(rule) else rule_file)(rule, rng)
        return made.data, Entry(name, kind, made.expect, made.description, made.skeleton)
    while True:  # a damage that does not apply to the drawn file: draw another file
        if detail in bmtr_damage.DAMAGES:
            made = bmtr_damage.apply(detail, rng, bmtr_draw.draft(rng, budget=1024).build())
        else:
            base = dumps(draw.animation(rng, budget=1024,
                                        with_properties=True if detail == "lie-nProperties" else None))
            made = damage.apply(detail, rng, base)
        if made is not None:
            data, expect, description = made
            return data, Entry(name, kind, expect, description)


def generate(folder: str | os.PathLike[str], *, count: int = DEFAULT_COUNT, seed: int = 0) -> Manifest:
    """Write ``count`` fuzz files and ``manifest.json`` into ``folder`` (created);
    a :class:`FileExistsError` for a folder whose files it would write over (above)."""
    if count < 0:  # before the folder is made: range() would make it an empty run
        raise ValueError(f"count must be at least 0, not {count}")
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    with _alone(out):
        return _generate(out, count, seed)


def _generate(out: Path, count: int, seed: int) -> Manifest:
    ours = _earlier_run(out)
    names = [file_name(i) for i in range(count)]
    stale = sorted(ours.difference(names))
    # Before a file is written the manifest lists, as pending, every file this run may
    # leave here, so the next run clears a run cut short and removes nothing else; it
    # lists no entry until every file is written (none describes another run's file).
    pending = Manifest(seed, (), (*names, *stale))
    pending.write(out)
    entries = []
    for i, name in enumerate(names):
        data, entry = _entry(i, seed)
        try:
            _put(out / name, data, replace=name in ours)
        except FileExistsError:  # made by another hand meanwhile: not ours to list
            Manifest(seed, (), tuple(n for n in pending.pending if n != name)).write(out)
            raise
        entries.append(entry)
    for name in stale:  # before the manifest stops listing them
        path = out / name
        if path.is_file() and not path.is_symlink():  # as it was when looked at
            path.unlink(missing_ok=True)
    manifest = Manifest(seed, tuple(entries))
    manifest.write(out)
    return manifest


@contextmanager
def _alone(out: Path) -> Iterator[None]:
    """The one run writing ``out``: another at once is refused (a lock on the folder,
    held until this run ends; the system drops it when a run is killed). Two runs at
    once each replaced the other's files, and the last manifest written described
    files the other run had made."""
    try:
        import fcntl
    except ImportError:  # Windows: no flock
        yield
        return
    fd = os.open(out, os.O_RDONLY)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise BlockingIOError(errno.EWOULDBLOCK, "another `rtmschema fuzz` run is writing "
                                  "this folder; wait for it to end or choose another",
                                  str(out)) from None
        except OSError:  # a file system without locks (some network ones): run unlocked
            pass
        yield
    finally:
        os.close(fd)


def _refused(path: Path, why: str) -> FileExistsError:
    return FileExistsError(errno.EEXIST, f"not written over: {why}", str(path))


def _earlier_run(out: Path) -> set[str]:
    """The generated files of earlier runs in ``out``, which this one replaces or removes:
    those its manifest.json (a fuzz manifest) lists as written or pending. Refused: any
    other file this run could write over or that is named as a generated one (in any
    letter case: a file system may ignore it), and anything but a regular file under
    such a name."""
    manifest = out / MANIFEST
    listed: set[str] | None = None  # no fuzz manifest here
    if os.path.lexists(manifest):
        if not manifest.is_file() or manifest.is_symlink():
            raise _refused(manifest, "not a regular file")
        try:
            earlier = Manifest.from_bytes(read_regular(manifest, MANIFEST_BYTES), manifest)
        except ValueError:
            raise _refused(manifest, "not an rtmschema fuzz manifest; choose a new or empty "
                                     "folder") from None
        listed = {e.file for e in earlier.entries}.union(earlier.pending)
    with os.scandir(out) as found:
        named = sorted((e for e in found if GENERATED.fullmatch(e.name.lower())),
                       key=lambda e: e.name)
    for entry in named:
        if not entry.is_file(follow_symlinks=False):
            raise _refused(Path(entry.path), "not a regular file")
        if listed is None:
            raise _refused(Path(entry.path), f"no {MANIFEST} here says an earlier "
                                             "`rtmschema fuzz` run wrote it; choose a new or "
                                             "empty folder")
        if entry.name not in listed:
            raise _refused(Path(entry.path), f"the {MANIFEST} here does not list it as an "
                                             "earlier `rtmschema fuzz` run's; move it away or "
                                             "choose a new or empty folder")
    return {e.name for e in named}


def _put(path: Path, data: bytes, *, replace: bool) -> None:
    """A new file is created where nothing is; a file of an earlier run (``replace``) is
    replaced by a new one, never written through a link or into its inode (a hard link
    elsewhere keeps its bytes); any other file is refused."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    except FileExistsError:
        if not replace:
            raise _refused(path, "made while this run was writing; choose a new or empty "
                                 "folder") from None
        atomic_write(path, data)
        return
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
    except OSError as exc:  # a full disk: say which file (the error names none)
        raise OSError(exc.errno, exc.strerror, str(path)) from None
