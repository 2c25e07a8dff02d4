"""``samplab`` run in the test's own process, returned as `subprocess.run` returns it.

A new interpreter per command costs 0.3-0.6 s here (numpy, numba, scipy and the kernels'
cache loaded again), and the tests of what commands print and refuse run hundreds of
them. `samplab` calls `analysis.cli.main`, the console script's function, with
``argv``; stdout and stderr are this call's own, warnings are printed to its stderr
rather than raised (as a process prints them), and the outputs the command names as
written are its own. The console script itself, as a user starts it, is what
tests/house runs (the tour, the built wheel, the set-up commands), and a test that
needs a process of its own (an interrupt, an environment variable, a umask) starts one.
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import sys
import warnings

from analysis import _io
from analysis.cli import main


def samplab(*args, cwd=None):
    """`subprocess.CompletedProcess` of ``samplab ARGS`` run in ``cwd``."""
    out, err = io.TextIOWrapper(io.BytesIO(), "utf-8"), io.StringIO()
    written, _io.written[:] = list(_io.written), []
    here = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
                warnings.catch_warnings():
            warnings.simplefilter("always")
            try:
                code = main([str(a) for a in args])
            except SystemExit as exc:                      # argparse's usage errors
                code = exc.code if isinstance(exc.code, int) else (exc.code is not None)
    finally:
        os.chdir(here)
        _io.written[:] = written
    out.flush()
    stdout = out.buffer.getvalue()          # bytes: a command may write its binary buffer
    return subprocess.CompletedProcess(["samplab", *map(str, args)], code, stdout.decode(),
                                       err.getvalue())


def samplab_process(*args, cwd=None, timeout=300):
    """``samplab ARGS`` in a process of its own, for what only a process has: its file
    descriptors (``-o /dev/stdout``), signals, environment and exit."""
    return subprocess.run([sys.executable, "-m", "analysis.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=timeout)
