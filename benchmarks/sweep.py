"""200 small cases: local process pool against a 2-worker Dask LocalCluster.

Prints both wall times and the Dask overhead per case. Run:
    python benchmarks/sweep.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path


SWEEP = """name = "bench"
seed = 1
trials = 4
output = "bench.csv"
integrands = ["disk", "gaussian", "edge", "step", "triangle"]
samplers = ["uniform", "jittered", "nrooks", "multijitter", "sobol"]
spp = [16, 32, 64, 128, 256, 512, 1024, 2048]
"""


def main():
    # Imported here, not at the top: Dask's worker processes re-import this file as
    # their main module, from a folder where _path is not importable.
    import _path  # noqa: F401  (must precede the samplers import)
    from analysis.studies.sweep import load_sweep, run_sweep

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.toml"
        path.write_text(SWEEP)
        sweep = load_sweep(path)
        cases = len(sweep.cases)
        timings = {}
        for executor in ("local", "dask"):
            start = time.perf_counter()
            run_sweep(sweep, executor=executor, workers=2)
            timings[executor] = time.perf_counter() - start
        from distributed import LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=":0") as cluster:
            run_sweep(sweep, executor="dask", scheduler=cluster.scheduler_address)   # warm
            start = time.perf_counter()
            run_sweep(sweep, executor="dask", scheduler=cluster.scheduler_address)
            timings["running"] = time.perf_counter() - start
        print(f"{cases} cases x {sweep.trials} trials on 2 workers")
        print(f"local process pool:          {timings['local']:.2f} s")
        print(f"dask, new LocalCluster:      {timings['dask']:.2f} s (start-up included)")
        print(f"dask, cluster already up:    {timings['running']:.2f} s")
        print(f"dask overhead per case:      {(timings['running'] - timings['local']) / cases * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
