"""Ctrl-C during a study, taken at a safe point.

Python raises KeyboardInterrupt wherever the main thread happens to be. Inside one of Dask's
blocking client calls (``Future.result``, ``Client.cancel``, ...) that point is
``distributed.utils.sync``, whose clean-up can then fail on the event loop and print a
traceback (distributed 2026.11: its ``cancel`` callback reads a ``future`` not yet assigned,
NameError; the results were kept, but the user is shown a crash). So while a study runs,
SIGINT only records the request, and the loop that collects results raises KeyboardInterrupt
between two batches, where nothing of Dask is mid-call. A Ctrl-C during the clean-up after
the last batch is recorded and dropped: the results are complete by then.
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Iterator

__all__ = ["Interrupt", "deferred_interrupt"]


class Interrupt:
    """Whether Ctrl-C was pressed; ``check()`` raises KeyboardInterrupt if it was."""

    def __init__(self) -> None:
        self.requested = False

    def _on_sigint(self, signum, frame) -> None:  # the signal handler: record, never raise
        self.requested = True

    def check(self) -> None:
        if self.requested:
            raise KeyboardInterrupt


@contextmanager
def deferred_interrupt() -> Iterator[Interrupt]:
    """SIGINT is recorded, not raised, inside the block.

    Nested blocks share the outer block's record. The handler is left alone off the main
    thread (Python delivers no KeyboardInterrupt there) and where SIGINT has a handler other
    than Python's default (ignored, say, under nohup, or the application's own)."""
    if threading.current_thread() is not threading.main_thread():
        yield Interrupt()
        return
    old = signal.getsignal(signal.SIGINT)
    outer = getattr(old, "__self__", None)
    if isinstance(outer, Interrupt):
        yield outer
        return
    flag = Interrupt()
    if old is not signal.default_int_handler:
        yield flag
        return
    signal.signal(signal.SIGINT, flag._on_sigint)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, old)
