"""Another tool reusing rtmschema: the grammar, the numpy API, and fuzz inputs for its own reader.

    python examples/reuse_grammar.py [FILE.rtm]      (default: examples/walk.rtm)

Three parts, each printing what it did (docs/grammar-reuse.md walks through them):

1. ``rtmschema.grammar`` directly (construct only): parse a file into a tree, edit
   a field, build the bytes, and see that only that field's bytes changed.
2. The numpy API: load, compute with the arrays (how far each bone's origin
   travels, how far its axes are from orthonormal), play it backwards, dump,
   and read the edit back (also through the text form).
3. Fuzz inputs for the tool's own reader (``tiny_reader`` below, written with
   ``struct`` the way a tool in another code base might): damaged files, built
   with the grammar, or from ``rtmschema.fuzz.generate`` when that is installed.
   The reader must reject bad input with its own error, never crash, and
   agree with rtmschema on every file it accepts.
"""

from __future__ import annotations

import struct
import sys
import tempfile
from pathlib import Path

import numpy as np
from construct import Container

import rtmschema
from rtmschema.grammar import NAME_SIZE, SIGNATURE, RtmFile, RtmFrame, RtmMdat, XYZTriplet

HERE = Path(__file__).resolve().parent


# --- 1. the grammar ---------------------------------------------------------------------

def edit_with_the_grammar(data: bytes) -> bytes:
    tree = RtmFile.parse(data)  # a construct Container, field names as in the spec
    n_bones = tree.nBones
    print(f"grammar: {tree.nFrames} frames x {n_bones} bones; a frame record is "
          f"{RtmFrame.sizeof(nBones=n_bones)} bytes; the first name field holds "
          f"{tree.BoneNames[0].rstrip(bytes(1))!r} and {tree.BoneNames[0].count(0)} zero bytes")
    tree.Vertex.z = -1.62  # the displacement per cycle
    first = tree.Frames[0].Components[0]
    first.Transform.Triplet[3] = Container(x=0.0, y=0.05, z=0.0)  # translate bone 0 in frame 0
    edited = RtmFile.build(tree)
    changed = [i for i, (a, b) in enumerate(zip(data, edited)) if a != b]
    print(f"grammar: built {len(edited)} bytes (same size: {len(edited) == len(data)}); "
          f"bytes changed at 0x{changed[0]:X}..0x{changed[-1]:X}, {len(changed)} in all")
    return edited


# --- 2. the numpy API ---------------------------------------------------------------------

def compute_with_numpy(data: bytes, out: Path) -> None:
    anim = rtmschema.loads(data)
    origin = anim.transforms[:, :, 3, :]  # (F, B, 3): each bone's translation row
    travel = np.linalg.norm(np.diff(origin, axis=0), axis=2).sum(axis=0)  # (B,)
    axes = anim.transforms[:, :, :3, :]  # (F, B, 3, 3): X, Y, Z axis rows
    skew = np.abs(axes @ axes.transpose(0, 1, 3, 2) - np.eye(3, dtype=np.float32)).max(axis=(0, 2, 3))
    for name, metres, worst in zip(anim.bones, travel, skew):
        print(f"numpy: {name:<12} origin travels {metres:7.4f}, orthonormality error {worst:.2e}")

    # Play it backwards: the frames' matrices in reverse order, times as they were.
    backwards = rtmschema.Animation(anim.bones, anim.times, anim.transforms[::-1].copy(),
                                    anim.displacement, anim.properties)
    path = out / "backwards.rtm"
    rtmschema.dump(backwards, path)  # atomic: a failed write leaves the old file
    back = rtmschema.load(path)
    assert back.transforms[0].tobytes() == anim.transforms[-1].tobytes()
    text = rtmschema.to_text(back)  # the lossless text form, for a diff or a hand edit
    assert rtmschema.dumps(rtmschema.from_text(text)) == path.read_bytes()
    print(f"numpy: wrote {path.name} ({path.stat().st_size} bytes), its first frame is the "
          f"last one read; its text form is {len(text.splitlines())} lines and builds back "
          "byte for byte")


# --- 3. fuzz inputs for a reader of one's own -------------------------------------------------

class TinyReadError(ValueError):
    """The tiny reader's own error for bad input."""


def tiny_reader(data: bytes) -> tuple[list[str], list[float]]:
    """Another tool's reader: bone names and frame times of a plain RTM file."""
    at = 0
    if data[:8] == b"RTM_MDAT":  # skip the properties block, checking every length
        if len(data) < 16:
            raise TinyReadError("truncated RTM_MDAT header")
        count = struct.unpack_from("<I", data, 12)[0]
        at = 16
        for _ in range(count):  # each property takes at least 6 bytes: a lying count ends soon
            at += 4
            for _field in ("name", "value"):
                if at >= len(data):
                    raise TinyReadError("truncated property")
                at += 1 + data[at]
        if at > len(data):
            raise TinyReadError("truncated property")
    if data[at:at + 8] != b"RTM_0101":
        raise TinyReadError(f"no RTM_0101 signature at {at}")
    if len(data) < at + 28:
        raise TinyReadError("truncated header")
    n_frames, n_bones = struct.unpack_from("<II", data, at + 20)
    frame = 4 + n_bones * (NAME_SIZE + 48)
    names_at = at + 28
    frames_at = names_at + NAME_SIZE * n_bones
    if len(data) != frames_at + n_frames * frame:  # size check before any allocation
        raise TinyReadError(f"{len(data)} bytes, the header claims {frames_at + n_frames * frame}")
    bones = [data[names_at + NAME_SIZE * b:][:NAME_SIZE].split(b"\0", 1)[0].decode("latin-1")
             for b in range(n_bones)]
    times = [struct.unpack_from("<f", data, frames_at + f * frame)[0] for f in range(n_frames)]
    return bones, times


def damaged_with_the_grammar(data: bytes) -> list[bytes]:
    """The ways real files get damaged, made from a good file at offsets the grammar gives."""
    tree = RtmFile.parse(data)
    plain = len(RtmMdat.build(tree.Mdat)) if tree.Mdat else 0  # where RTM_0101 starts
    counts = plain + len(SIGNATURE) + XYZTriplet.sizeof()  # nFrames, then nBones
    names = counts + 8

    def patched(at: int, value: int) -> bytes:
        return data[:at] + struct.pack("<I", value) + data[at + 4:]

    return [
        data[:7], data[:names - 1], data[:-1], data + b"\0", b"RTM_0102" + data[8:],
        patched(counts, tree.nFrames + 1), patched(counts, 0), patched(counts, 2**32 - 1),
        patched(counts + 4, 2**32 - 1), patched(counts + 4, tree.nBones - 1),
        patched(8 + 4, 2**32 - 1) if tree.Mdat else data,  # a lying property count
        *(data[:i] + bytes([data[i] ^ 0xFF]) + data[i + 1:] for i in range(0, len(data), 97)),
    ]


def fuzz_inputs(data: bytes, out: Path) -> tuple[str, list[bytes]]:
    try:  # the schema-driven generator, when this rtmschema has it (older ones lack it)
        from rtmschema.fuzz import generate
    except ImportError:
        return "built here with the grammar", damaged_with_the_grammar(data)
    folder = out / "fuzz"
    generate(folder, count=200, seed=0)
    return "rtmschema.fuzz.generate", [p.read_bytes() for p in sorted(folder.glob("*.rtm"))]


def feed_the_reader(data: bytes, out: Path) -> None:
    source, inputs = fuzz_inputs(data, out)
    accepted = rejected = 0
    disagreements = []
    for i, blob in enumerate(inputs):
        try:
            bones, times = tiny_reader(blob)  # anything but TinyReadError is a crash: a bug
        except TinyReadError:
            rejected += 1
            continue
        accepted += 1
        try:  # accepted: rtmschema must read the same values
            anim = rtmschema.loads(blob)
        except rtmschema.RtmError as exc:
            disagreements.append(f"input {i}: tiny_reader accepts it, rtmschema says {exc}")
            continue
        if list(anim.bones) != bones or np.array(times, np.float32).tobytes() != anim.times.tobytes():
            disagreements.append(f"input {i}: tiny_reader reads other values than rtmschema")
    print(f"fuzz: {len(inputs)} inputs ({source}): tiny_reader accepted {accepted}, "
          f"rejected {rejected} with its own error, crashed on none; "
          f"{len(disagreements)} disagreements with rtmschema")
    if disagreements:
        raise SystemExit("\n".join(disagreements))


def main(argv: list[str]) -> int:
    source = Path(argv[0]) if argv else HERE / "walk.rtm"
    data = source.read_bytes()
    edited = edit_with_the_grammar(data)
    with tempfile.TemporaryDirectory() as tmp:
        compute_with_numpy(edited, Path(tmp))
        feed_the_reader(data, Path(tmp))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
