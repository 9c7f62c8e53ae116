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

The manifest (JSON, ``"format": "rtmschema-fuzz-manifest"``, ``"version": 1``)
holds ``seed``, ``count``, ``rules`` (code -> ``slug``, ``severity``) and
``files``, one entry a file::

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

import os
from pathlib import Path

import numpy as np

from . import damage_bmtr as bmtr_damage, draw_bmtr as bmtr_draw, variants_bmtr as bmtr_variants, draw
from ..codec import dumps
from .damage import DAMAGES, damage
from .manifest import Entry, Expect, Manifest
from ..schema import Rule, file_rule_specs
from .variants import rule_file

#: The kinds in turn: two rule and two damage files for every valid one.
SCHEDULE = ("valid", "rule", "damage", "rule", "damage")
#: Every valid file of a turn divisible by this is a BMTR file.
BMTR_VALID_EVERY = 4
#: Files written by default: every rule of both schemas gets one.
DEFAULT_COUNT = 100


def is_bmtr(rule: Rule) -> bool:
    """Whether the rule's fail example is a BMTR file (the ``bmtr`` key)."""
    return "bmtr" in rule.examples["fail"].spec


def damage_names() -> list[str]:
    """The plain damages, then the BMTR ones, taking turns in this order."""
    return list(DAMAGES) + list(bmtr_damage.DAMAGES)


def _entry(i: int, seed: int) -> tuple[bytes, Entry]:
    """File ``i``: its bytes and manifest entry."""
    kind = SCHEDULE[i % len(SCHEDULE)]
    cycles, at = divmod(i, len(SCHEDULE))  # earlier files of this kind: its turn
    turn = cycles * SCHEDULE.count(kind) + SCHEDULE[:at].count(kind)
    rng = np.random.default_rng([seed, i])
    if kind == "valid":
        if turn % BMTR_VALID_EVERY == BMTR_VALID_EVERY - 1:
            made = bmtr_draw.draft(rng)
            return made.build(), Entry(f"{i:04d}-valid-bmtr.rtm", kind, Expect(),
                                       f"drawn from the value domains: {made.describe()}")
        data = dumps(draw.animation(rng, budget=16384 if turn % 10 == 9 else 4096))
        return data, Entry(f"{i:04d}-valid.rtm", kind, Expect(), "drawn from the value domains")
    if kind == "rule":
        every = list(file_rule_specs().values())  # a rule on configs needs no bytes
        rule = every[turn % len(every)]
        made = (bmtr_variants.rule_file if is_bmtr(rule) else rule_file)(rule, rng)
        return made.data, Entry(f"{i:04d}-rule-{rule.code}.rtm", kind, made.expect,
                                made.description, made.skeleton)
    names = damage_names()
    name = names[turn % len(names)]
    while True:  # a damage that does not apply to the drawn file: draw another file
        if name in bmtr_damage.DAMAGES:
            made = bmtr_damage.damage(name, rng, bmtr_draw.draft(rng, budget=1024).build())
        else:
            base = dumps(draw.animation(rng, budget=1024,
                                        with_properties=True if name == "lie-nProperties" else None))
            made = damage(name, rng, base)
        if made is not None:
            data, expect, description = made
            return data, Entry(f"{i:04d}-damage-{name}.rtm", kind, expect, description)


def generate(folder: str | os.PathLike[str], *, count: int = DEFAULT_COUNT, seed: int = 0) -> Manifest:
    """Write ``count`` fuzz files and ``manifest.json`` into ``folder`` (created)."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    entries = []
    for i in range(count):
        data, entry = _entry(i, seed)
        (out / entry.file).write_bytes(data)
        entries.append(entry)
    manifest = Manifest(seed, tuple(entries))
    manifest.write(out)
    return manifest
