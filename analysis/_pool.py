"""Work on a pool of forked processes that an interrupt stops at once and quietly.

A ``concurrent.futures`` pool passes Ctrl-C to every worker (one process group), each
prints its own traceback (23 lines for a 2-worker sweep), and leaving the pool waits for
the cases already running. Here the workers ignore SIGINT, the parent alone is told,
and on any error or interrupt the pool is terminated before the exception goes on.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys


def _quiet_worker():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def pool_size(workers, tasks):
    """The processes to start for ``tasks`` tasks: ``min(workers, tasks, cores)``, at
    least one.

    A process beyond the tasks only idles (``--workers 1000`` had forked about 740 for
    2 trials on 2 cores), and one beyond the machine's cores only shares them: every
    task is CPU-bound, so more processes than cores add memory (each imports numpy and
    numba), never speed. When the cap cuts a count above the cores, which only an
    explicit request gives, one line on stderr says so; a default (the cores) capped at
    fewer tasks is not worth a line.
    """
    cores = os.cpu_count() or 1
    size = max(1, min(workers, tasks, cores))
    if size < workers and workers > cores:
        print(f"samplab: workers {workers} capped at {size} (this machine's {cores} cores, "
              f"{tasks} tasks to run)", file=sys.stderr)
    return size


@contextlib.contextmanager
def process_pool(workers, tasks=None):
    """A ``multiprocessing`` pool of forked processes that ignore SIGINT, terminated at
    once when the block raises (an interrupt included): ``workers`` of them, or with
    ``tasks`` given, no more than the tasks (`pool_size`)."""
    if tasks is not None:
        workers = pool_size(workers, tasks)
    pool = multiprocessing.get_context("fork").Pool(workers, initializer=_quiet_worker)
    try:
        yield pool
    except BaseException:
        pool.terminate()
        raise
    else:
        pool.close()
    finally:
        pool.join()
