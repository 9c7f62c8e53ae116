"""Speed of rtmschema against its peers and the limit, as ratios in one run.

    python tools/bench.py [--quick]

For each file: ``loads`` and ``dumps`` against armaio 0.1.0 (``RtmFile.read`` /
``.write``; skipped with a note when it is not installed), against construct's
own parse of our grammar, and against a plain ``bytearray`` copy of the same
bytes (the limit); ``loads`` of the largest corpus BMTR file against armaio's
``read_rtm_file`` with the same skeleton (target 60x); binarising the posed 10 MB
animation (``dumps(anim, format="BMTR")``, v5) against armaio's plain ``RtmFile.write``
of it, the nearest operation a peer has (target 3x); ``check`` of a 10 MB file
against armaio's read (target 60x); ``rtmschema check -j 2`` of 60 copies of the
corpus against a plain loop reading them (target within 8x); ``rtmschema check`` of the real
addons in ../shared/addons as a fresh process (limit 2 s wall, startup included). Times are
the best of several runs; the machine is shared
and noisy, so compare the ratios, which come from the same run.
"""

from __future__ import annotations

import argparse
import io
import os
import resource
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path

import numpy as np

import rtmschema
from rtmschema import layout
from rtmschema.codec import decode
from rtmschema.grammar import RtmFile

ROOT = Path(__file__).resolve().parent.parent
CORPUS = ROOT.parent / "shared" / "corpus"

try:
    from armaio import rtm as armaio_rtm
    from armaio.rtm import RtmFile as ArmaioRtm
except ImportError:  # optional peer
    armaio_rtm = ArmaioRtm = None


def best(fn: Callable[[], object], budget: float = 2.0, most: int = 1000) -> float:
    """Best wall time of ``fn`` over repeated runs within about ``budget`` seconds, and
    of at least two when ``most`` allows: a first call is often the slowest (armaio's
    takes up to three times its best), and a ratio over it flatters us."""
    times: list[float] = []
    deadline = time.perf_counter() + budget
    while len(times) < most and (len(times) < 2 or time.perf_counter() < deadline):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def generated(n_frames: int = 2000, n_bones: int = 65) -> bytes:
    """A 10 MB file: 65 bones x 2000 frames of random matrices."""
    rng = np.random.default_rng(1)
    anim = rtmschema.Animation(
        tuple(f"Bone{b:02d}" for b in range(n_bones)),
        np.linspace(0, 1, n_frames, dtype=np.float32),
        rng.standard_normal((n_frames, n_bones, 4, 3)).astype(np.float32),
    )
    return rtmschema.dumps(anim)


def posed(n_frames: int = 2000, n_bones: int = 65) -> bytes:
    """A 10 MB file as exporters write them: rotations with a little skew, and
    junk after the NUL of every name field (as in ~90% of real files)."""
    rng = np.random.default_rng(2)
    q = rng.standard_normal((n_frames, n_bones, 4))
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    m = np.empty((n_frames, n_bones, 4, 3))
    m[..., 0, :] = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)], -1)
    m[..., 1, :] = np.stack([2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)], -1)
    m[..., 2, :] = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], -1)
    m[..., :3, :] *= 1 + rng.uniform(-0.005, 0.005, (n_frames, n_bones, 3, 1))  # export noise
    m[..., 3, :] = rng.uniform(-1, 1, (n_frames, n_bones, 3))
    anim = rtmschema.Animation(tuple(f"Bone{b:02d}" for b in range(n_bones)),
                               np.linspace(0, 1, n_frames, dtype=np.float32), m.astype(np.float32))
    data = bytearray(rtmschema.dumps(anim))
    frames = np.frombuffer(data, layout.frame_dtype(n_bones), offset=len(data)
                           - n_frames * layout.frame_dtype(n_bones).itemsize)
    names = frames["Components"]["BoneName"]
    names[..., 8:] = rng.integers(1, 256, names[..., 8:].shape, dtype=np.uint8)
    return bytes(data)


def bench_check(quick: bool) -> None:
    """rtmschema.check on a 10 MB file: target 60x faster than armaio reads it."""
    data = posed()
    budget = 0.5 if quick else 3.0
    print(f"\ncheck, posed 65 bones x 2000 frames: {len(data) / 1e6:.2f} MB")
    found = rtmschema.check(data)
    t_check = best(lambda: rtmschema.check(data), budget)
    row("rtmschema.check", t_check, len(data))
    print(f"  findings:               {len(found)}")
    if ArmaioRtm is None:
        print("  armaio not installed (pip install armaio==0.1.0): peer skipped")
        return
    t_read = best(lambda: ArmaioRtm.read(io.BytesIO(data)), budget, most=3 if quick else 5)
    row("armaio RtmFile.read", t_read, len(data), t_check)
    verdict = "ok" if t_read / t_check >= 60 else "TOO SLOW"
    print(f"  check vs armaio read:   {t_read / t_check:.0f}x faster (target 60x): {verdict}")


def bench_addons(quick: bool) -> None:
    """``rtmschema check ../shared/addons/`` (configs and 60 animations), as a user runs it:
    a fresh process, startup included; limit 2 s wall."""
    addons = ROOT.parent / "shared" / "addons"
    if not addons.is_dir():
        print("\ncheck addons: ../shared/addons is not there; skipped")
        return
    command = [sys.executable, "-m", "rtmschema", "check", str(addons)]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    size = sum(p.stat().st_size for p in addons.rglob("*") if p.is_file())
    print(f"\ncheck addons, {addons.name}/: {size / 1e6:.2f} MB in "
          f"{sum(1 for p in addons.rglob('*.rtm'))} animations and their configs")
    t_cli = best(lambda: subprocess.run(command, env=env, capture_output=True), 2.0 if quick else 10.0,
                 most=3 if quick else 10)
    row("rtmschema check FOLDER (process)", t_cli, size)
    t_copy = best(lambda: [p.read_bytes() for p in addons.rglob("*") if p.is_file()], 0.5)
    row("read every file (the limit)", t_copy, size)
    verdict = "ok" if t_cli < 2.0 else "TOO SLOW"
    print(f"  check vs reading:        {t_cli / t_copy:.0f}x the time")
    print(f"  wall, startup included:  {t_cli:.2f} s (limit 2 s): {verdict}")


#: BMTR ``loads`` against armaio's ``read_rtm_file``: at least this many times faster.
BMTR_TARGET = 60


def bench_bmtr(quick: bool) -> None:
    """rtmschema.loads of the largest corpus BMTR file (decode, LZO1X, conversion
    through OFP2_ManSkeleton) against armaio's read_rtm_file: target 60x."""
    binarised = [p for p in CORPUS.glob("*.rtm") if p.read_bytes()[:4] == b"BMTR"]
    if not binarised:
        return
    path = max(binarised, key=lambda p: p.stat().st_size)
    data = path.read_bytes()
    budget = 0.5 if quick else 2.0
    anim = rtmschema.loads(data)
    print(f"\nlargest BMTR corpus file {path.name}: {len(data) / 1e6:.2f} MB, "
          f"v{anim.version}, {anim.n_frames} frames x {anim.n_bones} bones")
    t_loads = best(lambda: rtmschema.loads(data), budget)
    t_load = best(lambda: rtmschema.load(path), budget)
    t_check = best(lambda: rtmschema.check(data), budget)
    row("rtmschema.loads", t_loads, len(data))
    row("rtmschema.load (from the path)", t_load, len(data))
    row("rtmschema.check", t_check, len(data))
    if armaio_rtm is None:
        print("  armaio not installed (pip install armaio==0.1.0): peer skipped")
        return
    skeleton = armaio_rtm.OFP2_MANSKELETON_LOWERCASE
    t_peer = best(lambda: armaio_rtm.read_rtm_file(str(path), skeleton), budget, most=3 if quick else 5)
    row("armaio read_rtm_file", t_peer, len(data), t_loads)
    verdict = "ok" if t_peer / t_loads >= BMTR_TARGET else "TOO SLOW"
    print(f"  BMTR loads vs armaio:   {t_peer / t_loads:.0f}x faster (target {BMTR_TARGET}x): {verdict}")


def bench_folder(quick: bool) -> None:
    """``rtmschema check -j 2`` of a game's worth of files, 60 copies of the corpus
    (symbolic links in a temporary folder), against a plain Python loop reading
    the same files: target within 8x. The command runs as a user runs it, a new
    process with its byte-code compiled (into a temporary cache). Printed beside it:
    what any check pays before its first file (startup), and the floor under every
    check of these files, startup and decoding them with no rule run."""
    corpus = sorted(CORPUS.glob("*.rtm"))
    if not corpus:
        return
    copies = 10 if quick else 60
    budget = 1.0 if quick else 10.0
    with tempfile.TemporaryDirectory() as tmp, tempfile.TemporaryDirectory() as cache:
        for i in range(copies):
            folder = Path(tmp, f"copy{i:02d}")
            folder.mkdir()
            for path in corpus:
                (folder / path.name).symlink_to(path)
        paths = sorted(Path(tmp).rglob("*.rtm"))
        size = sum(p.stat().st_size for p in paths)
        print(f"\n{len(paths)} files, {copies} copies of the corpus: {size / 1e6:.0f} MB")
        env = {**os.environ, "PYTHONPATH": str(Path(rtmschema.__file__).resolve().parents[1]),
               "PYTHONPYCACHEPREFIX": cache}
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        command = [sys.executable, "-m", "rtmschema", "check", "-j", "2", tmp]

        cpu = {"check": [], "read": []}  # CPU seconds: what a loaded machine does not blur

        def check() -> None:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            done = subprocess.run(command, env=env, stdout=subprocess.DEVNULL, check=False)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            assert done.returncode in (0, 1), done
            cpu["check"].append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)

        def read() -> None:
            start = time.process_time()
            for p in paths:
                p.read_bytes()
            cpu["read"].append(time.process_time() - start)

        check()  # compiles the byte-code; the files are then in the page cache too
        t_read = best(read, budget / 4)
        t_check = best(check, budget, most=5)
        # what any check costs before its first file: Python, numpy, the package, the schemas
        smallest = min(corpus, key=lambda p: p.stat().st_size)
        one = [sys.executable, "-m", "rtmschema", "check", str(smallest)]
        t_start = best(lambda: subprocess.run(one, env=env, stdout=subprocess.DEVNULL), budget / 4,
                       most=10)
        # and what no check can go below: decoding every file, no rule run, in this process
        t_decode = best(lambda: [decode(p.read_bytes()) for p in paths], budget / 4, most=3)
    row("plain Python loop reading them", t_read, size)
    row("rtmschema check -j 2", t_check, size, t_read)
    verdict = "ok" if t_check / t_read <= 8 else "TOO SLOW"
    print(f"  check vs reading:       {t_check / t_read:.1f}x the time (target within 8x): {verdict}")
    print(f"  startup alone:          {t_start:.3f} s, {t_start / t_read:.1f}x the reading "
          f"(rtmschema check of the smallest file, {smallest.stat().st_size} bytes)")
    floor = t_start + t_decode / 2
    print(f"  floor, no rule run:     {floor:.3f} s, {floor / t_read:.1f}x the reading (startup, then "
          f"decoding every file, {t_decode:.3f} s, split over two cores)")
    print(f"  CPU time, check/read:   {min(cpu['check'][1:]) / min(cpu['read']):.1f}x "
          f"(both workers' and the parent's; on two idle cores the time is about half that)")


def bench_binarise(quick: bool) -> None:
    """dumps(anim, format="BMTR") of the posed 10 MB animation (matrices to
    quaternions and half floats, the v5 compression rule) against armaio's
    plain RtmFile.write of the same animation: target 3x."""
    data = posed()
    anim = rtmschema.loads(data)
    budget = 0.5 if quick else 2.0
    out = rtmschema.dumps(anim, format="BMTR")
    print(f"\nbinarise, posed 65 bones x 2000 frames: {len(data) / 1e6:.2f} MB plain -> "
          f"{len(out) / 1e6:.2f} MB BMTR v5")
    t_ours = best(lambda: rtmschema.dumps(anim, format="BMTR"), budget)
    row("rtmschema.dumps(format='BMTR')", t_ours, len(data))
    if ArmaioRtm is None:
        print("  armaio not installed (pip install armaio==0.1.0): peer skipped")
        return
    peer = ArmaioRtm.read(io.BytesIO(data))
    t_peer = best(lambda: peer.write(io.BytesIO()), budget, most=3 if quick else 5)
    row("armaio RtmFile.write (plain)", t_peer, len(data), t_ours)
    verdict = "ok" if t_peer / t_ours >= 3 else "TOO SLOW"
    print(f"  binarise vs armaio write: {t_peer / t_ours:.1f}x faster (target 3x): {verdict}")


def peak_memory(fn: Callable[[], object]) -> int:
    tracemalloc.start()
    try:
        result = fn()
        return tracemalloc.get_traced_memory()[1], result
    finally:
        tracemalloc.stop()


def row(label: str, seconds: float, size: int, ref: float | None = None) -> None:
    mbs = size / seconds / 1e6
    ratio = f"{seconds / ref:10.0f}x" if ref else ""
    print(f"  {label:<34}{seconds * 1e3:11.3f} ms{mbs:11.1f} MB/s {ratio}")


def bench_file(name: str, data: bytes, quick: bool) -> dict[str, float]:
    size = len(data)
    budget = 0.5 if quick else 2.0
    print(f"\n{name}: {size / 1e6:.2f} MB")
    anim = rtmschema.loads(data)
    t = {
        "copy": best(lambda: bytearray(data), budget),
        "loads": best(lambda: rtmschema.loads(data), budget),
        "dumps": best(lambda: rtmschema.dumps(anim), budget),
        "construct": best(lambda: RtmFile.parse(data), budget, most=1 if quick else 3),
    }
    mem, _ = peak_memory(lambda: rtmschema.loads(data))
    print(f"  {'':<34}{'time':>14}{'speed':>16}  its time / ours")
    row("bytearray copy (the limit)", t["copy"], size)
    row("rtmschema.loads", t["loads"], size)
    row("rtmschema.dumps", t["dumps"], size)
    row("construct RtmFile.parse", t["construct"], size, t["loads"])
    if ArmaioRtm is not None:
        peer = ArmaioRtm.read(io.BytesIO(data))
        t["armaio_read"] = best(lambda: ArmaioRtm.read(io.BytesIO(data)), budget, most=3)
        t["armaio_write"] = best(lambda: peer.write(io.BytesIO()), budget, most=3)
        row("armaio RtmFile.read", t["armaio_read"], size, t["loads"])
        row("armaio RtmFile.write", t["armaio_write"], size, t["dumps"])
    print(f"  loads / copy speed:     {t['copy'] / t['loads']:.2f}x of the limit")
    print(f"  loads vs construct:     {t['construct'] / t['loads']:.0f}x faster")
    if ArmaioRtm is not None:
        print(f"  loads vs armaio:        {t['armaio_read'] / t['loads']:.0f}x faster")
        print(f"  dumps vs armaio:        {t['armaio_write'] / t['dumps']:.0f}x faster")
    else:
        print("  armaio not installed (pip install armaio==0.1.0): peer skipped")
    print(f"  loads peak memory:      {mem / size:.2f}x the file size (besides the input bytes)")
    return t


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs, for a smoke test")
    args = parser.parse_args()
    plain = [p for p in CORPUS.glob("*.rtm") if p.read_bytes()[:4] != b"BMTR"]
    if plain:
        largest = max(plain, key=lambda p: p.stat().st_size)
        bench_file(f"largest plain corpus file {largest.name}", largest.read_bytes(), args.quick)
    bench_file("generated 65 bones x 2000 frames", generated(), args.quick)
    bench_bmtr(args.quick)
    bench_binarise(args.quick)
    bench_check(args.quick)
    bench_folder(args.quick)
    bench_addons(args.quick)


if __name__ == "__main__":
    main()
