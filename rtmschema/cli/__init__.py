"""The ``rtmschema`` command line: a thin layer over the library.

Each sub-command lives in its own module here with ``register(subparsers)``
(adds its parser and sets ``func``); ``func(args) -> int`` returns the exit
code: 0 clean, 1 findings at error level, 2 usage or input errors.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
from collections.abc import Sequence

from ..errors import RtmError
from .errors import UsageError, describe, error

#: Sub-command modules, in the order ``--help`` lists them.
COMMANDS = ("check", "info", "convert", "dump", "build", "docs", "ksy", "fuzz")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rtmschema",
        description="Read, check and convert RTM animation files (Operation Flashpoint, Arma).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    # Building the parser imports every command. A Ctrl-C inside a C extension's
    # import (numpy's) comes out as an ImportError, so it is held back until the
    # imports are done (a few hundred ms at most) and then raised here.
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        try:
            parser = build_parser()
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
        args = parser.parse_args(argv)
        return args.func(args)
    except BrokenPipeError:
        # The reader went away (`| head`): stop quietly, as Unix tools do, and
        # keep Python from complaining again when it flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except (UsageError, RtmError, OSError, MemoryError) as exc:
        # Bad input or an unreadable/unwritable path: one line, never a traceback.
        error(describe(exc))
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
