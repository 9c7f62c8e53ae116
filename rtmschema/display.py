"""How file names and other user-given text appear in text output.

A file name can hold any byte but ``/`` and NUL: a newline would forge report
lines, an escape sequence would drive the terminal, and a byte that is not
UTF-8 (a lone surrogate after ``os.fsdecode``) cannot even be printed. Such
characters are shown as Python escapes (``\\n``, ``\\x1b``, ``\\udcff``).
"""

from __future__ import annotations


def shown(text: str) -> str:
    """``text`` with every character that is not printable escaped, so that it
    takes one line and is printed as it is."""
    if text.isprintable():
        return text
    return "".join(ch if ch.isprintable() else ascii(ch)[1:-1] for ch in text)
