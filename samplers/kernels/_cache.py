"""Where the compiled kernels' disk caches live, and when they are dropped.

numba writes a cached kernel beside its source (``__pycache__/*.nbi``, ``*.nbc``) by
default. For an installed samplab that folder is inside site-packages, which pip never
cleans up: its RECORD does not list the caches, so an uninstall (or the switch from
``make demo``'s install to ``make test``'s editable one) leaves ``raytrace/`` and
``samplers/`` behind as empty namespace packages that shadow the reinstalled ones, and a
read-only site-packages cannot cache at all. So samplab's kernels cache in a per-user
folder instead (`cache_root`: ``$SAMPLAB_CACHE_DIR``, else the platform's user cache
folder, ``~/.cache/samplab`` on Linux), one subfolder per source folder, named by that
folder's real path so two checkouts never share a cache and a symlinked spelling of one
folder finds the same one. Other packages' numba functions keep numba's own rules.

numba also keys a kernel's cache by that kernel's own file. A kernel that compiles in
helpers or constants from other files keeps their old machine code after only those
files change, so a working tree can run, and test, code that is no longer there
(`raytrace._kernels._pixel_means` compiles in `raytrace/_fill*.py` and
`samplers.kernels`). `drop_stale_caches` stamps a kernel's sources together and deletes
its folder's caches when the stamp changes. An installed wheel's sources never change,
so there it only writes the stamp once.
"""

from __future__ import annotations

import glob
import hashlib
import os
import tempfile

ENVIRONMENT = "SAMPLAB_CACHE_DIR"
_HERE = os.path.dirname(os.path.abspath(__file__))
# what every kernel compiles in from samplers: these routines and ONE_MINUS
SAMPLERS_SOURCES = (os.path.join(_HERE, "*.py"), os.path.join(os.path.dirname(_HERE), "_validate.py"))
# the source folders whose kernels cache here: samplab's three packages, wherever installed
_PACKAGES = ("samplers", "raytrace", "analysis")
_TOP = os.path.dirname(os.path.dirname(os.path.realpath(_HERE)))
_ROOTS = tuple(os.path.join(_TOP, name) + os.sep for name in _PACKAGES)


def cache_root() -> str:
    """The folder that holds samplab's kernel caches: ``$SAMPLAB_CACHE_DIR`` when set
    (a user moves the caches there), else the platform's per-user cache folder for
    samplab (``$XDG_CACHE_HOME/samplab`` or ``~/.cache/samplab`` on Linux)."""
    chosen = os.environ.get(ENVIRONMENT)
    if chosen:
        return os.path.abspath(os.path.expanduser(chosen))
    from numba.misc.appdirs import AppDirs

    return AppDirs(appname="samplab", appauthor=False).user_cache_dir


def cache_folder(source_file) -> str:
    """The cache folder of the kernels defined in ``source_file``: one per source
    folder, named by the folder and a hash of its real path."""
    folder = os.path.dirname(os.path.realpath(source_file))
    digest = hashlib.sha1(folder.encode()).hexdigest()[:16]
    return os.path.join(cache_root(), "kernels", f"{os.path.basename(folder)}_{digest}")


def _writable(path):
    try:
        os.makedirs(path, exist_ok=True)
        tempfile.TemporaryFile(dir=path).close()
        return True
    except OSError:
        return False


def kernel_cache_path(source_file):
    """Where the kernels of ``source_file`` cache: its `cache_folder`, else (where that
    cannot be written) a per-user folder in the temporary directory; None where neither
    can be written."""
    preferred = cache_folder(source_file)
    user = getattr(os, "getuid", lambda: "user")()
    spare = os.path.join(tempfile.gettempdir(), f"samplab-{user}", os.path.basename(preferred))
    return next((path for path in (preferred, spare) if _writable(path)), None)


def _ours(source_file):
    return os.path.realpath(source_file).startswith(_ROOTS)


_installed = [False]


def install_locator():
    """Put samplab's cache locator first in numba's list, once a process; it answers
    for samplab's own source files only. Called by `jit` before any kernel is made
    (numba picks a kernel's cache folder when it decorates it)."""
    if _installed[0]:
        return
    from numba.core import caching

    class SamplabCacheLocator(caching._SourceFileBackedLocatorMixin, caching._CacheLocator):
        """numba's cache locator for samplab's kernels: `cache_folder` of the source
        file, or a per-user folder in the temporary directory where that cannot be
        written; never the package's own folder."""

        def __init__(self, py_func, py_file, path):
            self._py_file = py_file
            self._lineno = py_func.__code__.co_firstlineno
            self._cache_path = path

        def get_cache_path(self):
            return self._cache_path

        @classmethod
        def from_function(cls, py_func, py_file):
            if not os.path.exists(py_file) or not _ours(py_file):
                return None
            path = kernel_cache_path(py_file)
            # None: numba's own rules (its user-wide folder) decide
            return None if path is None else cls(py_func, py_file, path)

    # numba 0.68 dropped the underscore of _CacheImpl
    impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl
    impl._locator_classes.insert(0, SamplabCacheLocator)
    _installed[0] = True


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


def drop_stale_caches(module_file, patterns, name, cache=None):
    """Delete numba's caches (``*.nbi``, ``*.nbc``) of the kernels beside
    ``module_file`` (in ``cache``, default `kernel_cache_path` of it) when the stamp of the
    files matching ``patterns`` (globs in that folder) and of samplers' kernel sources
    (always included) differs from the one recorded there as ``name``.stamp; then
    record it. Returns the number of files deleted. Nothing that cannot be read or
    written stops an import."""
    folder = os.path.dirname(os.path.abspath(module_file))
    try:
        cache = kernel_cache_path(module_file) if cache is None else cache
        if cache is None:
            return 0
        stamp = sources_stamp(tuple(os.path.join(folder, p) for p in patterns) + SAMPLERS_SOURCES)
    except (OSError, ImportError):
        return 0
    record = os.path.join(cache, f"{name}.stamp")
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
