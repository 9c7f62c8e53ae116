"""The ``rtmschema`` command line: a thin layer over the library.

Each sub-command lives in its own module here with ``register(subparsers)``
(adds its parser and sets ``func``); ``func(args) -> int`` returns the exit
code: 0 clean, 1 findings at error level, 2 usage or input errors.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from .. import __version__
from ..errors import RtmError

#: Sub-command modules, in the order ``--help`` lists them.
COMMANDS = ("check", "rule", "diff", "info", "convert", "binarize", "dump", "build", "preview", "plot",
            "docs", "ksy", "fuzz")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rtmschema",
        description="Read, check and convert RTM animation files (Operation Flashpoint, Arma).",
    )
    parser.add_argument("--version", action="version", version=f"rtmschema {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def reason(exc: BaseException) -> str:
    """What went wrong with an input, without Python's ``[Errno N]``."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return str(exc)


def error_text(exc: BaseException) -> str:
    """``PATH: No such file or directory`` for a system error on a path, else the message."""
    if isinstance(exc, OSError) and exc.filename is not None:
        return f"{exc.filename}: {reason(exc)}"
    return reason(exc)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except BrokenPipeError:
        # The reader went away (`| head`): stop quietly, as Unix tools do, and
        # keep Python from complaining again when it flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except (RtmError, OSError) as exc:
        # Bad input or an unreadable/unwritable path: one line, never a traceback.
        print(f"rtmschema: error: {error_text(exc)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
