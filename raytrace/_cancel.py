"""Renders that their caller can stop between chunks (the explorer: a newer request
replaces an older one within milliseconds, not at the end of a render of minutes)."""

from __future__ import annotations

import contextlib
import contextvars

_CANCELLED = contextvars.ContextVar("raytrace_cancelled", default=None)


class Cancelled(Exception):
    """A render stopped by the ``cancelled`` of its `cancellable` block."""


@contextlib.contextmanager
def cancellable(cancelled):
    """Within the block, every render this thread starts asks ``cancelled()`` before each
    chunk (at most ``chunk_rays`` rays, 2**16 by default: milliseconds apart) and stops
    with `Cancelled` once it says True.

    A scope rather than an argument of `render`: the explorer reaches its renders
    through the error table's trials and timings (`analysis.table.case_row`), which
    need not carry it. Each thread has its own scope (a context variable).
    """
    token = _CANCELLED.set(cancelled)
    try:
        yield
    finally:
        _CANCELLED.reset(token)


def stop_check():
    """What a render asks before each chunk: None outside a `cancellable` block, else a
    callable raising `Cancelled` once the block's ``cancelled()`` says True. Taken in the
    render's own thread, so its chunk threads ask the same one."""
    cancelled = _CANCELLED.get()
    if cancelled is None:
        return None

    def check():
        if cancelled():
            raise Cancelled("a newer request replaced this render")
    return check
