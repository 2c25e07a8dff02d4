"""Outputs that never destroy anything: a file appears complete or not at all.

What a path names decides how it is written (as GNU coreutils and a shell's ``>`` do):

- a regular file, or a new one: written to a temporary file in the target's folder,
  flushed to disk and renamed over it, so a failure leaves the old file whole; an
  existing file keeps its permission bits (and its owner, where allowed);
- a symbolic link: followed; its target is written as above and the link stays;
- a character or block device, a FIFO, or a file with more than one hard link: the
  output is made in full in a private temporary file, then copied into the path
  itself (a device is never replaced by a regular file, a link never broken);
- ``-``: standard output, the same way.

`check_output` finds every problem a path has before any work starts and names the
path as the user typed it; `written` lists what this process has written, so an
interrupted command can say which files exist.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import stat
import sys
import tempfile

STDOUT = "-"
#: every output this process finished, as the user named it (for an interrupted command)
written: list[str] = []


def _umask():
    """The process's umask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _describe(path, option):
    return f"{option} {path!r}" if option else repr(path)


def _is_stream(status):
    mode = status.st_mode
    return (stat.S_ISCHR(mode) or stat.S_ISBLK(mode) or stat.S_ISFIFO(mode)
            or (stat.S_ISREG(mode) and status.st_nlink > 1))


def _status(path):
    """``os.stat`` of what ``path`` names, links followed; None where nothing is there yet."""
    try:
        return os.stat(path)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as exc:
        raise ValueError(f"{path!r}: {exc.strerror}") from None


def check_output(path, option="-o", *, probe=True):
    """Raise ValueError, naming ``path`` as given, unless it can be written.

    Checked before any work: ``-`` is always fine; an existing path must not be a
    folder and must be writable; a regular file's (or a link target's) folder must
    exist, be a folder and take a new file (tried by making and removing one, unless
    ``probe`` is False: `atomic_path` makes its own temporary file there next).
    """
    path = os.fspath(path)
    where = _describe(path, option)
    if path == STDOUT:
        return
    if not path:
        raise ValueError(f"{option} needs a file name, got an empty string")
    status = _status(path)
    if status is not None:
        if stat.S_ISDIR(status.st_mode):
            raise ValueError(f"{where} is a folder; give a file name")
        if not (stat.S_ISREG(status.st_mode) or _is_stream(status)):
            raise ValueError(f"{where} is not a regular file, a device or a FIFO")
        if not os.access(path, os.W_OK):
            raise ValueError(f"{where} is not writable")
        if _is_stream(status):
            return
    target = os.path.realpath(path)
    folder = os.path.dirname(target)
    shown = os.path.dirname(os.path.abspath(path)) if target == os.path.abspath(path) else folder
    if not os.path.exists(folder):
        raise ValueError(f"{where}: the folder {shown!r} does not exist")
    if not os.path.isdir(folder):
        raise ValueError(f"{where}: {shown!r} is not a folder")
    if not probe:
        return
    try:                                       # the one honest test of a folder: write in it
        fd, probe_path = tempfile.mkstemp(prefix=".samplab-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe_path)
    except OSError as exc:
        raise ValueError(f"{where}: cannot write in the folder {shown!r} ({exc.strerror})") from None


def _keep_metadata(tmp, status):
    """``tmp`` gets the replaced file's permission bits and, where allowed, its owner."""
    if status is None:                         # mkstemp makes 0600; a new file follows the umask
        os.chmod(tmp, 0o666 & ~_umask())
        return
    os.chmod(tmp, stat.S_IMODE(status.st_mode))
    with contextlib.suppress(OSError):
        if (status.st_uid, status.st_gid) != (os.getuid(), os.getgid()):
            os.chown(tmp, status.st_uid, status.st_gid)


def _fsync_folder(folder):
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _copy_into(tmp, path):
    """Copy the finished ``tmp`` into ``path`` (stdout, a device, a FIFO, a hard link)."""
    with open(tmp, "rb") as source:
        if path == STDOUT:
            sys.stdout.flush()
            shutil.copyfileobj(source, sys.stdout.buffer)
            sys.stdout.buffer.flush()
        else:
            with open(path, "wb") as sink:
                shutil.copyfileobj(source, sink)


@contextlib.contextmanager
def atomic_path(path, option="-o", *, record=True):
    """A temporary path to write (same suffix as ``path``); put in place only on success.

    Errors name ``path`` as given, never the temporary file. ``record=False`` keeps a
    working file (a sweep's part) out of `written`.
    """
    path = os.fspath(path)
    check_output(path, option, probe=False)    # the mkstemp below is the probe
    status = None if path == STDOUT else _status(path)
    stream = path == STDOUT or (status is not None and _is_stream(status))
    target = path if stream else os.path.realpath(path)
    suffix = os.path.splitext(path if stream else target)[1]
    folder = None if stream else os.path.dirname(target)
    try:
        fd, tmp = tempfile.mkstemp(prefix=".samplab-", suffix=suffix, dir=folder)
        os.close(fd)
    except OSError as exc:
        raise OSError(exc.errno, exc.strerror, path) from None
    try:
        yield tmp
        if stream:
            with _uninterrupted():
                _copy_into(tmp, path)
                _record(path, record)
            os.unlink(tmp)
        else:
            _keep_metadata(tmp, status)
            with open(tmp, "rb+") as handle:
                os.fsync(handle.fileno())
            with _uninterrupted():
                os.replace(tmp, target)
                _record(path, record)
            _fsync_folder(folder)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        if isinstance(exc, OSError) and getattr(exc, "filename", None) in (tmp, target):
            raise OSError(exc.errno, exc.strerror, path) from None
        raise


def _record(path, record):
    if record and path != STDOUT:
        written.append(path)


@contextlib.contextmanager
def _uninterrupted():
    """Ctrl-C held back while a file is put in place and named in `written`: a ^C that
    landed between the two (the folder's fsync after the rename took long enough under
    load) left a file the interrupted command did not name. Held at Python's level (a
    handler that notes the signal, then the previous one called): blocking SIGINT in
    this thread does not, since the kernel then hands it to another (a pool's)."""
    import signal  # on use: 0.9 ms the CLI's --help does not need

    caught = []
    try:
        previous = signal.signal(signal.SIGINT, lambda *frame: caught.append(frame))
    except ValueError:                  # not the main thread: signals are not its to take
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if caught and callable(previous):
            previous(*caught[0])
        elif caught and previous == signal.SIG_DFL:
            os.kill(os.getpid(), signal.SIGINT)


@contextlib.contextmanager
def atomic_open(path, mode="w", option="-o", *, record=True):
    """Open a temporary file for ``path``; it takes ``path``'s place only on success."""
    with atomic_path(path, option, record=record) as tmp, open(tmp, mode) as handle:
        yield handle


def write_text(path, text, option="-o"):
    """``text`` to stdout when ``path`` is None or ``-``, else atomically to the file."""
    if path is None or path == STDOUT:
        sys.stdout.write(text)
    else:
        with atomic_open(path, option=option) as handle:
            handle.write(text)


def _plain(value):
    """``value`` with NaN and infinities as None and numpy scalars and arrays as plain
    Python numbers and lists (strict JSON: RFC 8259 has no NaN)."""
    import numpy as np  # on use: the CLI imports _io before it parses

    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value, indent=None):
    """JSON text any strict parser reads: NaN and infinities written as null."""
    import json  # here, not above: the CLI imports _io before it parses (1 ms)

    return json.dumps(_plain(value), indent=indent, allow_nan=False)
