"""Atomic output: a file appears complete or not at all."""

from __future__ import annotations

import contextlib
import os
import tempfile


def _umask():
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path):
    """A temporary path beside ``path`` (same suffix); renamed over ``path`` on success."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f"output folder {folder!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=".samplab-", suffix=os.path.splitext(path)[1], dir=folder)
    os.close(fd)
    # mkstemp makes the file 0600; a written file follows the user's umask like any other
    os.chmod(tmp, 0o666 & ~_umask())
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_open(path, mode="w"):
    """Open a temporary file beside ``path``; rename it over ``path`` only on success."""
    with atomic_path(path) as tmp, open(tmp, mode) as handle:
        yield handle


def write_text(path, text):
    """``text`` to stdout when ``path`` is None, else atomically to the file."""
    import sys

    if path is None:
        sys.stdout.write(text)
    else:
        with atomic_open(path) as handle:
            handle.write(text)
