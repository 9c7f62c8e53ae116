"""Rules on the 32-byte bone-name fields: the header's (``bones[b]``) and each
frame's copy (``frames[f].components[b].name``).

Names are compared as uint8 arrays (what a name is: :mod:`rtmschema.namefields`). A
frame's field matches the header's name when it holds the same bytes up to and
including the header name's NUL; the padding after it does not count.
The per-frame fields are compared eight bytes at a time, as uint64 words.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ... import namefields
from ...grammar import NAME_SIZE
from ...namefields import COLUMNS
from .base import Context, Finding, counter, frame_chunks, rule


def _any_word(words: np.ndarray) -> np.ndarray:
    """(..., n) uint64 -> (...) bool: any bit set in a field's words."""
    if words.shape[-1] == 1:
        return words[..., 0] != 0
    out = words[..., 0] | words[..., 1]  # (cheaper than a copy of the first, then |=)
    for k in range(2, words.shape[-1]):
        out |= words[..., k]
    return out != 0


def _text(field: np.ndarray) -> str:
    return repr(namefields.text(field))


def _bone(b: int | np.integer) -> tuple[str, int]:
    return ("bones", int(b))


def _component(f: int | np.integer, b: int | np.integer) -> tuple[str, int, str, int, str]:
    return ("frames", int(f), "components", int(b), "name")


@dataclass(frozen=True)
class _Names:
    """The header's names and how each frame's fields relate to them."""

    lengths: np.ndarray     # (B,) header name lengths
    keys: np.ndarray        # (B, 32) header names, zero from the NUL on
    differs: np.ndarray     # (F, B) the frame's name is not the header's
    frame_keys: np.ndarray  # (k, 32) names of the differing fields, in np.nonzero(differs) order
    padded: np.ndarray      # (F, B) non-zero bytes after the frame field's NUL


def _analyse(ctx: Context) -> _Names:
    header, frames = ctx.header_names, ctx.frame_names
    lengths = namefields.lengths(header)
    keys = namefields.names_only(header, lengths)
    # bytes that must equal the header's: the name and its NUL (if it has one)
    expect = np.where(COLUMNS <= lengths[:, None], 0xFF, 0).astype(np.uint8)
    key_words, expect_words = keys.view("<u8"), expect.view("<u8")  # (B, 4)
    # words past every name's NUL cannot differ from the header
    n_name = min(4, (int(lengths.max(initial=0)) + 8) // 8)
    fields = frames.view(f"V{NAME_SIZE}")[..., 0]  # (F, B): each field one opaque item
    differs = np.empty(frames.shape[:2], bool)
    padded = np.empty(frames.shape[:2], bool)
    for part in frame_chunks(*frames.shape[:2]):
        # The chunk's fields copied whole, in one pass over the frames' bytes (a
        # word at a time would pass over them once a word), as (f, B, 4) words,
        # the first n_name XOR the header's. Past the NUL the keys are zero, so
        # there it is the field's own bytes: a field that does not differ is
        # padded exactly when any bit is left.
        words = fields[part].copy().view("<u8").reshape(*fields[part].shape, 4)
        words[..., :n_name] ^= key_words[:, :n_name]
        differs[part] = _any_word(words[..., :n_name] & expect_words[:, :n_name])
        padded[part] = _any_word(words)
    padded &= ~differs
    # fields whose name differs: measure from their own NUL
    odd = frames[differs]
    odd_lengths = namefields.lengths(odd)
    padded[differs] = (namefields.padding(odd, odd_lengths) != 0).any(-1)
    return _Names(lengths, keys, differs, namefields.names_only(odd, odd_lengths), padded)


def _names(ctx: Context) -> _Names:
    return ctx.shared("names", _analyse)


def _renamed(ctx: Context, by_case: bool) -> Iterator[Finding]:
    """Frame fields naming another bone than the header (``by_case``: only in letter case)."""
    names = _names(ctx)
    if not names.differs.any():
        return
    f, b = np.nonzero(names.differs)
    same_folded = (namefields.folded(names.frame_keys) == namefields.folded(names.keys[b])).all(-1)
    for i in np.nonzero(same_folded == by_case)[0]:
        found, expected = _text(names.frame_keys[i]), _text(names.keys[b[i]])
        how = "only in letter case" if by_case else "at this index"
        yield Finding(_component(f[i], b[i]),
                      f"{found} differs from the header's name {expected} {how} "
                      f"(bones[{b[i]}])")


@rule("RTM201")
def component_name(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    return _renamed(ctx, by_case=False)


@rule("RTM202")
def component_name_case(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    return _renamed(ctx, by_case=True)


@rule("RTM203")
def bone_duplicate(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    header = ctx.header_names
    lengths = namefields.lengths(header)
    keys = namefields.folded(namefields.names_only(header, lengths)).tobytes()
    first: dict[bytes, int] = {}  # (np.unique(axis=0) costs a quarter of a small file's check)
    for b, empty in enumerate((lengths == 0).tolist()):
        a = first.setdefault(keys[b * NAME_SIZE:(b + 1) * NAME_SIZE], b)
        if a == b or empty:
            continue
        yield Finding(_bone(b), f"{_text(header[b])} equals bones[{a}] {_text(header[a])} "
                                f"ignoring case; expected unique names (the game ignores case)")


@rule("RTM204")
def bone_name_empty(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    for b in np.nonzero(ctx.header_names[:, 0] == 0)[0]:
        yield Finding(_bone(b), "an empty name; expected a bone name")


@rule("RTM205")
def bone_name_unterminated(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    for b in np.nonzero(namefields.lengths(ctx.header_names) == NAME_SIZE)[0]:
        yield Finding(_bone(b), f"the {NAME_SIZE}-byte field holds no NUL; expected a name of "
                                f"at most {NAME_SIZE - 1} bytes and its terminator")


def _header_padded(ctx: Context) -> np.ndarray:
    """(B,) bool: the header's field of the bone holds junk after its NUL."""
    return (namefields.padding(ctx.header_names, _names(ctx).lengths) != 0).any(-1)


def _padded_bones(ctx: Context, in_header: np.ndarray) -> np.ndarray:
    """(B,) bool: any of the bone's fields holds junk after its NUL (RTM206's findings)."""
    return in_header | _names(ctx).padded.any(0)


@rule("RTM206")
def bone_name_padding(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    """One finding per bone, at its first field with junk (header, then frames)."""
    header = ctx.header_names
    names = _names(ctx)
    in_header = _header_padded(ctx)
    padded = names.padded
    # Most real files pad every name with junk: the fields are counted, and the first
    # padded one searched for, only for bones not padded in every frame (a sum and an
    # argmax over every column cost more), and one finding a bone is made cheaply.
    in_frames = np.full(len(header), len(padded))
    some = np.nonzero(~padded.all(0))[0]
    in_frames[some] = np.count_nonzero(padded[:, some], axis=0)
    first = np.zeros(len(header), int)
    late = some[in_frames[some] > 0]
    if len(late):  # (argmax refuses an empty column)
        first[late] = padded[:, late].argmax(0)
    first_frame = first.tolist()
    counts = (in_frames + in_header).tolist()
    fields = len(padded) + 1
    for b in np.nonzero(_padded_bones(ctx, in_header))[0].tolist():
        at = _bone(b) if in_header[b] else _component(first_frame[b], b)
        yield Finding(at, f"non-zero bytes after the NUL of {_text(names.keys[b])} in {counts[b]} "
                          f"of its {fields} name fields; expected zero padding")


@counter("RTM206")
def count_bone_name_padding(ctx: Context, params: Mapping[str, Any]) -> int:
    return int(np.count_nonzero(_padded_bones(ctx, _header_padded(ctx))))


@rule("RTM207")
def bone_name_charset(ctx: Context, params: Mapping[str, Any]) -> Iterator[Finding]:
    names = _names(ctx)
    keys = names.keys
    bad = ((keys < 0x20) | (keys >= 0x7F)) & (COLUMNS < names.lengths[:, None])
    for b in np.nonzero(bad.any(-1))[0]:
        found = ", ".join(f"0x{keys[b, i]:02X} at {i}" for i in np.nonzero(bad[b])[0])
        yield Finding(_bone(b), f"{_text(keys[b])} holds non-ASCII or control bytes "
                                f"({found}); expected printable ASCII")
