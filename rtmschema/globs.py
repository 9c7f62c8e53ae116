"""What the two pattern languages share: a glob's wildcards within a name as a regular
expression (the path globs of ``check PATH`` in :mod:`rtmschema.checks.files`, the
``exclude`` and ``per-file-ignores`` patterns in :mod:`rtmschema.cli.settings`; each
reads ``**`` its own way)."""

from __future__ import annotations

import re


def char_class(pattern: str, at: int) -> tuple[str, int] | None:
    """The class ``[...]`` starting at ``pattern[at]``, as a regex matching one character
    of a name (never ``/``), and the index after its ``]``; None when no ``]`` closes it
    (the ``[`` is then an ordinary character). As :mod:`fnmatch`: ``!`` first negates,
    a ``]`` first (after any ``!``) is a member, ``a-z`` is a range, and a range that
    runs backwards (``z-a``) holds nothing."""
    start = at + 1
    if pattern.startswith("!", start):
        start += 1
    end = pattern.find("]", start + 1 if pattern.startswith("]", start) else start)
    if end < 0:
        return None
    negate = start > at + 1
    body, members, i = pattern[start:end], [], 0
    while i < len(body):
        if i + 2 < len(body) and body[i + 1] == "-":
            if body[i] <= body[i + 2]:
                members.append(f"{re.escape(body[i])}-{re.escape(body[i + 2])}")
            i += 3
        else:
            members.append(re.escape(body[i]))
            i += 1
    if negate:
        return f"[^/{''.join(members)}]", end + 1
    return (f"(?!/)[{''.join(members)}]" if members else "(?!)"), end + 1  # [--0] holds /


def name_piece(pattern: str, at: int) -> tuple[str, int]:
    """The glob token at ``pattern[at]`` within a name (``*``, ``?``, a class, or an
    ordinary character) as a regex, and the index after it."""
    ch = pattern[at]
    found = char_class(pattern, at) if ch == "[" else None
    if found is not None:
        return found
    return ("[^/]*" if ch == "*" else "[^/]" if ch == "?" else re.escape(ch)), at + 1
