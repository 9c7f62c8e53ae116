"""BMTR rule files: each RTM6xx rule's schema fail example (a ``bmtr:`` example),
moved and varied with a seed, breaking that rule and nothing else.

The example's structure is kept and varied as :mod:`rtmschema.fuzz.variants` does
for plain files, within what the BMTR rules can see:

- each of its bones the conversion skeleton has becomes another skeleton bone
  (so it stays known, RTM605), each it lacks a drawn name the skeleton lacks;
  skeleton bones are inserted around them;
- its times go through :func:`~rtmschema.fuzz.variants.vary_times` (frames inserted);
- the version (3, 4, 5) and compression are drawn unless the example sets
  them; every pose is a random unit quaternion and translation, keystones are
  drawn for v4 and v5;
- the planted deviation moves with its frame and bone, and its value is
  redrawn within what breaks the rule and only it: a lying nBones, a frame's
  bone count, a frame-time count that keeps the checked times a clean prefix,
  a quaternion (0, 0, 0, w) with |w| far from 1 (converted, that is the
  identity, so no plain transform rule sees it), bytes appended, an unknown
  version. RTM607 also gets a compression flag other than 0 and 2 (v5) and an
  LZO1X stream cut short by an end-of-stream instruction at its start (it
  gives fewer bytes than declared).

Where ``loads`` refuses the file (RTM602, RTM603, RTM606, RTM607, see
:mod:`rtmschema.bmtr.codec`) the planted code is the manifest's fault, at the
offset the clean file's fields lie at. Info-level findings of the example
(RTM105 on the frames before a cut) are not listed.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

import numpy as np

from . import draw
from .. import grammar
from ..bmtr.reader import read_bmtr
from .draw_bmtr import Draft, keystones, pick_bones, quaternions, skeleton_bones, translations
from ..checks.diagnostics import Severity
from ..errors import PathPart, render_path
from ..schema.examples import DEFAULT_BMTR_BONES, DEFAULT_TIMES
from .manifest import Expect, Fault
from ..schema import Expected, Rule, rule_specs
from .variants import RuleFile, every_slot, merge, move_path, slots, vary_times

#: The BMTR rules whose files ``loads`` refuses: their code is the manifest's fault.
REFUSED = ("RTM602", "RTM603", "RTM606", "RTM607", "RTM608")
_END_OF_STREAM = bytes.fromhex("110000")
RULE_CODE = "RTM607"  # undecodable BMTR data
MEMORY_CODE = "RTM608"  # declared counts beyond the memory limit
_PART = re.compile(r"(\w+)(?:\[(\d+)\])?")


def parts_of(path: str) -> tuple[PathPart, ...]:
    """The parts of a rendered data path: ``frames[2].nElements`` -> ("frames", 2, "nElements")."""
    out: list[PathPart] = []
    for m in _PART.finditer(path):
        out.append(m[1])
        if m[2] is not None:
            out.append(int(m[2]))
    return tuple(out)


def _other(rng: np.random.Generator, truth: int, choices: list[int]) -> int:
    return int(rng.choice([c for c in choices if c != truth]))


class _Variation:
    """One ``bmtr:`` example varied: ``draft`` (clean), ``moved`` old -> new indexes."""

    def __init__(self, rng: np.random.Generator, spec: Mapping[str, Any]) -> None:
        self.rng = rng
        opts = spec["bmtr"] or {}
        self.moved: dict[str, list[int]] = {"properties": []}
        known = set(skeleton_bones())
        old = [str(b).lower() for b in spec.get("bones", DEFAULT_BMTR_BONES)]
        n_known = sum(b in known for b in old)
        extra = int(rng.integers(0, min(60, len(known) - n_known) + 1))
        picks = iter(pick_bones(rng, n_known + extra))
        taken = set(known)
        renamed = [next(picks) if b in known else draw.text(rng, draw.field("bone_names"), taken)
                   for b in old]
        inserts = {slot: [next(picks) for _ in range(k)]
                   for slot, k in slots(rng, every_slot(renamed), extra).items()}
        bones, self.moved["bones"] = merge(renamed, inserts)
        times, self.moved["frames"] = vary_times(rng, spec.get("times", DEFAULT_TIMES))
        version = int(opts.get("version", rng.choice(grammar.BMTR_VERSIONS)))
        shape = (len(times), len(bones))
        q, t = quaternions(rng, shape), translations(rng, shape)
        for entry in opts.get("translations", ()):
            t[self._at(entry)] = entry["xyz"]
        n_keys = int(rng.integers(0, 4)) if version >= 4 else 0
        self.draft = Draft(tuple(bones), np.array(times, np.float32), q, t,
                           np.zeros(3, np.float32), keystones(rng, n_keys), version,
                           bool(opts.get("compress", rng.random() < 0.5)))

    def _at(self, entry: Mapping[str, Any]) -> tuple[int, int]:
        return self.moved["frames"][entry["frame"]], self.moved["bones"][entry["bone"]]

    def lies(self, opts: Mapping[str, Any], n_old: int) -> dict[str, Any]:
        """The example's lying counts, moved and redrawn."""
        rng, d = self.rng, self.draft
        n_bones, n_frames = len(d.bones), d.n_frames
        out: dict[str, Any] = {}
        if "n_bones" in opts:
            out["n_bones"] = _other(rng, n_bones, [0, 1, n_bones - 1, n_bones + 1, 2**31 - 1,
                                                   2**32 - 1, int(rng.integers(2**32))])
        if "frame_bones" in opts:
            out["frame_bones"] = {self.moved["frames"][e["frame"]]:
                                  _other(rng, n_bones, list(range(1, 2 * n_bones + 2)))
                                  for e in opts["frame_bones"]}
        if "n_times" in opts:
            cut = opts["n_times"]
            if cut < n_old:  # the times kept are a prefix of the clean ones
                out["n_times"] = int(rng.integers(1, self.moved["frames"][cut] + 1))
            else:  # padding after the last frame is never read as a frame's
                out["n_times"] = n_frames + int(rng.integers(1, 9))
        return out

    def quaternions(self, opts: Mapping[str, Any]) -> None:
        """The example's quaternions moved; one (0, 0, 0, w) gets another w far from 1."""
        tolerance = rule_specs()["RTM604"].parameters["tolerance"].default
        for entry in opts.get("quaternions", ()):
            x, y, z, w = (float(v) for v in entry["xyzw"])
            if (x, y, z) == (0, 0, 0):
                size = float(self.rng.choice((self.rng.uniform(0.05, 1 - 5 * tolerance),
                                              self.rng.uniform(1 + 5 * tolerance, 1.95))))
                w = float(self.rng.choice((-1, 1))) * size
            self.draft.quaternions[self._at(entry)] = (x, y, z, w)


def _corrupt(rng: np.random.Generator, v: _Variation, clean: bytes,
             example: tuple[str, int]) -> tuple[bytes, Fault, str]:
    """RTM607's damage: the example's (an unknown version, ``example``: its path
    and offset) or, when the file has them, a bad compression flag or a stream
    cut short; the bytes, the fault and what was done."""
    bmtr, _ = read_bmtr(clean)
    spans = [(("times",), bmtr.times_span)] + [(("frames", f), s)
                                              for f, s in enumerate(bmtr.frame_spans)]
    kinds = ["example"]
    if v.draft.version >= 5:
        kinds.append("flag")
    if any(s.compressed for _, s in spans):
        kinds.append("stream")
    kind = str(rng.choice(kinds))
    out = bytearray(clean)
    if kind == "example":
        path, at = example
        value = int(rng.choice([0, 1, 2, 6, 7, 2**32 - 1, int(rng.integers(6, 2**32))]))
        out[at:at + 4] = value.to_bytes(4, "little")
        return bytes(out), Fault(RULE_CODE, at, path), f"version {value}"
    if kind == "flag":
        parts, span = spans[rng.integers(len(spans))]
        flag = int(rng.choice([b for b in range(256) if b not in (grammar.BMTR_RAW, grammar.BMTR_LZO)]))
        at = span.data_offset - 1
        out[at] = flag
        return bytes(out), Fault(RULE_CODE, at, render_path((*parts, "compressed"))), \
            f"compression flag {flag}"
    packed = [(parts, s) for parts, s in spans if s.compressed]
    parts, span = packed[rng.integers(len(packed))]
    at = span.data_offset
    out[at:at + len(_END_OF_STREAM)] = _END_OF_STREAM
    return bytes(out), Fault(RULE_CODE, at, render_path((*parts, "data"))), \
        f"the LZO1X stream of {render_path(parts)} ended at its start"


def _over_limit(rng: np.random.Generator, clean: bytes, fault: Fault) -> tuple[bytes, str]:
    """RTM608's damage, as its example: the header of ``clean`` declaring some
    hundred frames of some ten thousand (empty) names, the names and a
    frame prefix each there as zeros, and as many (zero) frame times, which the
    declared poses far outrun. Unlike the example, the times agree with nFrames."""
    # under 256 frames the times stay raw (under 1024 bytes) in v3 and v4 too
    n_names, n_frames = int(rng.integers(10_000, 20_000)), int(rng.integers(200, 256))
    out = bytearray(clean[:fault.offset + 4 + 4 + 8])  # up to NoOfBones, after nFrames, Generally0, nBones
    out[fault.offset:fault.offset + 4] = n_frames.to_bytes(4, "little")
    out[-8:] = n_names.to_bytes(4, "little") * 2
    version = int.from_bytes(clean[4:8], "little")
    times_at = len(out) + n_names + (8 if version >= 4 else 0)  # after the names and keystones (none)
    out += bytes(times_at - len(out) + 5 + 4 * n_frames + 5 * n_frames + int(rng.integers(64, 1024)))
    out[times_at:times_at + 4] = n_frames.to_bytes(4, "little")  # as many (zero) times: no RTM603
    return bytes(out), f"; {n_frames} frames of {n_names} empty names declared in {len(out)} bytes"


def rule_file(rule: Rule, rng: np.random.Generator) -> RuleFile:
    """A BMTR file that breaks ``rule`` (an RTM6xx rule) and nothing else."""
    example = rule.examples["fail"]
    spec = example.spec
    opts = spec["bmtr"] or {}
    v = _Variation(rng, spec)
    v.quaternions(opts)
    clean = v.draft.build()
    draft = v.draft.with_lies(**v.lies(opts, len(spec.get("times", DEFAULT_TIMES))))
    data = draft.build()
    severity = {c: Severity.parse(r.severity) for c, r in rule_specs().items()}
    findings = sorted((Expected(f.code, move_path(f.path, v.moved)) for f in example.findings(rule.code)
                       if severity[f.code] >= Severity.WARNING), key=lambda f: (f.code, f.path))
    mine = next(f for f in findings if f.code == rule.code)
    others = tuple(f for f in findings if f is not mine)
    raw = spec.get("raw", {})
    what = ""
    fault = None
    if rule.code in REFUSED:
        fault = Fault(rule.code, read_bmtr(clean)[0].offset_of(parts_of(mine.path)), mine.path)
    if "append_hex" in raw:
        extra = rng.integers(0, 256, int(rng.integers(1, 65)), np.uint8).tobytes()
        data += extra
        what = f"; {len(extra)} bytes appended"
    if rule.code == MEMORY_CODE:  # a file of its own: its findings stay where the example has them
        assert fault is not None
        data, what = _over_limit(rng, clean, fault)
        others = tuple(f for f in example.findings(rule.code) if f.code not in (rule.code, "RTM603"))
    elif "overwrite" in raw:
        assert fault is not None and rule.code == RULE_CODE  # the only other example that overwrites
        data, fault, what = _corrupt(rng, v, data, (fault.path, fault.offset))
        what = f"; {what}"
    expect = Expect(others, fault) if fault is not None else Expect(tuple(findings))
    return RuleFile(data, expect, None,
                    f"{rule.code} {rule.slug}: the schema's fail example varied "
                    f"({draft.describe()}{what}); {rule.summary}")
