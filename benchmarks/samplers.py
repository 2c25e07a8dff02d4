"""Time samplab's samplers against peers measured in the same run.

1. 1,000,000 2D points per sampler against scipy.stats.qmc.LatinHypercube(d=2).
2. Batched per-pixel patterns (batch=65536, n=16, dim=2) against `uniform`, the two
   timed in alternation.
3. One 256-point 2D Poisson-disk pattern (`poisson`, warm) against scipy's
   qmc.PoissonDisk(...).fill_space() at the same radius, timed in alternation.

Prints ratios (samplab time / peer time); smaller is faster. Run:
    python benchmarks/samplers.py
"""

from __future__ import annotations

import time

import _path  # noqa: F401  (must precede the samplers import)
from _path import best_of  # noqa: E402
import numpy as np  # noqa: E402
from scipy.stats import qmc  # noqa: E402

import samplers  # noqa: E402

TARGETS_LHS = {"nrooks": 0.8, "jittered": 0.3, "multijitter": 1.5, "cmj": 1.5}


def size_for(name, n):
    """n, or for a sampler that takes squares only (oa) the next square it takes."""
    info = samplers.info(name)
    if info.accepts(n):
        return n
    side = int(np.ceil(np.sqrt(n)))
    while not info.accepts(side * side):
        side += 1
    return side * side


def main():
    n = 1_000_000
    lhs = best_of(lambda: qmc.LatinHypercube(d=2, rng=0).random(n))
    print(f"1,000,000 2D points; peer scipy LatinHypercube: {lhs * 1e3:.1f} ms")
    print(f"{'sampler':<12} {'ms':>9} {'x LHS':>7}  target")
    for name in samplers.names():
        if name == "poisson":
            continue
        fn, size = samplers.get(name), size_for(name, n)
        t = best_of(lambda: fn(size, 2, rng=1), repeats=3) * n / size     # per 1,000,000 points
        target = TARGETS_LHS.get(name)
        mark = "" if target is None else f"<= {target}  {'ok' if t / lhs <= target else 'MISSED'}"
        print(f"{name:<12} {t * 1e3:9.1f} {t / lhs:7.2f}  {mark}")

    batch, spp = 65536, 16
    print(f"\nbatch={batch}, n={spp}, dim=2; peer samplab uniform, timed in alternation with "
          "each sampler (5 rounds, ratio of best times)")
    print(f"{'sampler':<12} {'ms':>9} {'x unif':>7}  target")
    for name in samplers.names():
        fn = samplers.get(name)
        count = 64 if name == "poisson" else batch
        times, base = [], []
        for _ in range(1 if name == "poisson" else 5):
            base.append(best_of(lambda: samplers.uniform(spp, 2, rng=0, batch=batch), repeats=1))
            times.append(best_of(lambda: fn(spp, 2, rng=1, batch=count), repeats=1) * batch / count)
        t, b = min(times), min(base)
        mark = "(exempt, serial)" if name == "poisson" else f"<= 10  {'ok' if t / b <= 10 else 'MISSED'}"
        print(f"{name:<12} {t * 1e3:9.1f} {t / b:7.2f}  {mark}")

    poisson_against_scipy()


def poisson_against_scipy(n=256, rounds=7, patterns=20, target_ms=20.0):
    """Median ms per n-point 2D pattern of `poisson` (after its first call) and of scipy's
    fill_space at the same first radius, in ``rounds`` alternating rounds."""
    from samplers.families.poisson import start_radius

    start = time.perf_counter()
    samplers.poisson(n, 2, rng=0)
    first = time.perf_counter() - start
    radius = start_radius(n, 2)
    ours, scipys = [], []
    for r in range(rounds):
        for k in range(patterns):
            start = time.perf_counter()
            samplers.poisson(n, 2, rng=1000 * r + k + 1)
            ours.append(time.perf_counter() - start)
        start = time.perf_counter()
        qmc.PoissonDisk(2, radius=radius, rng=r).fill_space()
        scipys.append(time.perf_counter() - start)
    t, peer = np.median(ours), np.median(scipys)
    print(f"\npoisson, n={n}, dim=2 (first call, numba compile or cache load: {first:.2f} s); "
          f"peer scipy PoissonDisk fill_space at r={radius:.4f}, {rounds} alternating rounds, "
          "medians")
    print(f"{'sampler':<12} {'ms':>9} {'x scipy':>7}  target")
    print(f"{'scipy':<12} {peer * 1e3:9.2f} {1.0:7.2f}")
    print(f"{'poisson':<12} {t * 1e3:9.2f} {t / peer:7.3f}  < {target_ms:g} ms  "
          f"{'ok' if t * 1e3 < target_ms else 'MISSED'}")


if __name__ == "__main__":
    main()
