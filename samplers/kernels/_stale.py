"""Cached kernels that outlive their sources.

numba keys a function's disk cache by that function's own file (path, modification
time, size). A kernel that compiles in helpers or constants from other files keeps their
old machine code after only those files change, so a working tree can run, and test,
code that is no longer there (`raytrace._kernels._pixel_means` compiles in
`raytrace/_fill*.py` and `samplers.kernels`). `drop_stale_caches` stamps a kernel's
sources together and deletes its folder's caches when the stamp changes. An installed
wheel's sources never change, so there it only writes the stamp once (or nothing, where
it cannot write).
"""

from __future__ import annotations

import glob
import os

_HERE = os.path.dirname(os.path.abspath(__file__))
# what every kernel compiles in from samplers: these routines and ONE_MINUS
SAMPLERS_SOURCES = (os.path.join(_HERE, "*.py"), os.path.join(os.path.dirname(_HERE), "_validate.py"))


def sources_stamp(patterns):
    """Folder and file name, mtime (ns) and size of every file the glob ``patterns``
    match, one a line. Names, not paths: the same sources reached through a symlink or
    a copy (benchmarks/tour.py links raytrace/ into its folder) give the same stamp, so
    two spellings of one folder do not drop each other's caches in turn."""
    paths = sorted({os.path.realpath(path) for pattern in patterns for path in glob.glob(pattern)})
    lines = []
    for path in paths:
        status = os.stat(path)
        name = os.path.join(os.path.basename(os.path.dirname(path)), os.path.basename(path))
        lines.append(f"{name} {status.st_mtime_ns} {status.st_size}")
    return "\n".join(lines)


def drop_stale_caches(module_file, patterns, name):
    """Delete numba's caches (``*.nbi``, ``*.nbc``) beside ``module_file`` (its folder's
    __pycache__) when the stamp of the files matching ``patterns`` (globs in that folder)
    and of samplers' kernel sources (always included) differs from the one recorded there as
    ``name``.stamp; then record it. Returns the number of files deleted. Nothing that
    cannot be read or written stops an import."""
    folder = os.path.dirname(os.path.abspath(module_file))
    cache = os.path.join(folder, "__pycache__")
    record = os.path.join(cache, f"{name}.stamp")
    try:
        stamp = sources_stamp(tuple(os.path.join(folder, p) for p in patterns) + SAMPLERS_SOURCES)
    except OSError:
        return 0
    try:
        with open(record) as handle:
            if handle.read() == stamp:
                return 0
    except OSError:
        pass
    deleted = 0
    for path in glob.glob(os.path.join(cache, "*.nb[ic]")):
        try:
            os.remove(path)
            deleted += 1
        except OSError:
            pass
    try:
        os.makedirs(cache, exist_ok=True)
        partial = f"{record}.{os.getpid()}"
        with open(partial, "w") as handle:
            handle.write(stamp)
        os.replace(partial, record)
    except OSError:
        pass
    return deleted
