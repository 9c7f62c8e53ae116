"""Work spread over worker processes that Ctrl-C stops at once.

SIGINT goes to the whole process group: workers that saw it would die in the
middle of the pool's bookkeeping, and the parent would wait for them forever.
So workers ignore it (they are born with it blocked, so no signal can slip in
before they ignore it), and the parent, on KeyboardInterrupt, ignores any
further Ctrl-C, terminates the workers and waits for them before it exits.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def _worker_start() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@contextmanager
def mapped(func: Callable[[T], R], items: Sequence[T], jobs: int,
           chunksize: int = 4) -> Iterator[Iterator[R]]:
    """``map(func, items)`` in order, over ``jobs`` processes when there is more than
    one job and one item; leaving the block stops every worker, whatever happened."""
    if jobs <= 1 or len(items) <= 1:
        yield map(func, items)
        return
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        pool = multiprocessing.Pool(min(jobs, len(items)), initializer=_worker_start)
    except BaseException:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        raise
    handler = signal.getsignal(signal.SIGINT)
    try:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a Ctrl-C held back arrives here
        yield pool.imap(func, items, chunksize)
        pool.close()
    except BaseException:
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not cut the clean-up
        pool.terminate()
        raise
    finally:
        pool.join()
        signal.signal(signal.SIGINT, handler)
