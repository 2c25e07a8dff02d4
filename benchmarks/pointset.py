"""Point-set metrics against public peers measured in the same run.

- PCF of 4096 and 65,536 points (samplab's cKDTree counts) against an O(N^2) numpy
  pair-distance histogram (4096 points only: 65,536 would need 17 GB);
- exact periodogram against the direct sum (see benchmarks/spectrum.py for the full one);
- L2-star discrepancy of 65,536 points (samplab's sort-and-Fenwick form) against
  scipy.stats.qmc.discrepancy's pairwise sum, and the exact star discrepancy of
  65,536 points (kinetic sweep; the O(n^2) sweep it replaced, target < 10 s) with
  its peak memory;
- the centred, wrap-around and mixture discrepancies (samplab's O(n log n) forms)
  of 4096 and 65,536 points against scipy's pairwise sums, with their differences
  (at 4096 also from the exactly summed closed form);
- `samplab analyse` of 65,536 sobol-owen points and `samplab discrepancy sobol
  --n 65536 --trials 2`: wall time and peak memory of each command (targets < 15 s,
  < 500 MB);
- sobol-owen and pmj02, 65,536 points (UTK's pmj02: 138 s, 1.1 GB);
- PSA's effective Nyquist and oscillation of 4096 points (periodogram to 6 sqrt(N)).
Run:
    python benchmarks/pointset.py
"""

from __future__ import annotations

import functools
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np


def main():
    import _path  # noqa: F401  (must precede the samplers import)
    from scipy.stats import qmc

    import samplers
    from _path import best_of
    from analysis.spatial import d_hex, pair_correlation

    for n in (4096, 65536):
        pts = samplers.uniform(n, rng=0)
        t = best_of(lambda: pair_correlation(pts, bins=200))
        print(f"PCF {n} points, 200 bins (histogram): {t:.3f} s   (targets < 1 s at 4096, < 10 s at 65536)")
        t = best_of(lambda: pair_correlation(pts, bins=200, smoothing=0.05), repeats=1)
        print(f"PCF {n} points, 200 radii (Gaussian kernel): {t:.3f} s")
    print(f"peak RSS after the PCFs: {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20:.2f} GiB"
          "   (target < 1 GiB)")
    pts = samplers.uniform(4096, rng=0)

    def brute():
        d = np.abs(pts[:, None, :] - pts[None, :, :])
        d = np.minimum(d, 1 - d)
        r = np.hypot(d[..., 0], d[..., 1])[np.triu_indices(4096, 1)]
        return np.histogram(r / d_hex(4096), bins=200, range=(0, 2.5))
    t_brute = best_of(brute, repeats=1)
    t_ours = best_of(lambda: pair_correlation(pts, bins=200))
    print(f"O(N^2) numpy PCF of 4096 points: {t_brute:.2f} s ({t_brute / t_ours:.0f}x samplab's)")
    from analysis.discrepancy import l2_star_discrepancy, star_discrepancy_2d
    big = samplers.sobol(65536, rng=0)
    l2_star_discrepancy(big[:8]), star_discrepancy_2d(big[:8])        # compile
    t_ours = best_of(lambda: l2_star_discrepancy(big))
    t_scipy = best_of(lambda: qmc.discrepancy(big, method="L2-star"), repeats=1)
    print(f"L2-star discrepancy of 65536 points: samplab {t_ours:.3f} s, scipy {t_scipy:.2f} s "
          f"({t_scipy / t_ours:.0f}x; target < 1 s), difference "
          f"{abs(l2_star_discrepancy(big) - qmc.discrepancy(big, method='L2-star')):.1e}")
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t = best_of(lambda: star_discrepancy_2d(big), repeats=1)
    grown = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before, 0) / 2**10
    start = time.perf_counter()
    swept = star_discrepancy_2d(big, method="sweep")
    t_sweep = time.perf_counter() - start
    print(f"exact star discrepancy of 65536 points: {t:.2f} s, kinetic tournament (the O(n^2) "
          f"sweep it replaced: {t_sweep:.2f} s, {t_sweep / t:.0f}x; target < 10 s), peak RSS grew "
          f"{grown:.0f} MB (the rank grid took 32 GB); the two values "
          f"{abs(swept - star_discrepancy_2d(big)):.0e} apart")
    centred_family(big)
    t = best_of(lambda: samplers.sobol_owen(65536, rng=0))
    print(f"sobol-owen 65536 points: {t * 1e3:.1f} ms")
    t = best_of(lambda: samplers.pmj02(65536, rng=0))
    print(f"pmj02 65536 points: {t * 1e3:.1f} ms   (target < 2 s)")
    from analysis.spectrum import effective_nyquist, oscillation, periodogram
    pts = samplers.pmj02(4096, rng=0)

    def spectral():
        p = periodogram(pts, 384)
        return effective_nyquist(p, 4096), oscillation(p, 4096)
    t = best_of(spectral, repeats=2)
    print(f"effective Nyquist + oscillation of 4096 points (exact periodogram, k_max 384): {t:.2f} s")
    commands()


@functools.lru_cache(maxsize=1)
def _oracle():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "tests" / "test_discrepancy_fast.py"
    spec = importlib.util.spec_from_file_location("discrepancy_oracle", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def exactly_summed(points, method):
    """The test suite's oracle (tests/analysis/test_discrepancy_fast.py): scipy's closed form with
    every product summed by math.fsum."""
    return _oracle().exactly_summed(points, method)


def centred_family(big):
    """CD, WD, MD: samplab's O(n log n) forms against scipy's pairwise sums."""
    from scipy.stats import qmc

    from _path import best_of
    from analysis.discrepancy import centred_family_discrepancy

    for n in (4096, 65536):
        pts = big[:n]
        for method in ("CD", "WD", "MD"):
            ours = centred_family_discrepancy(pts, method)
            t_ours = best_of(lambda: centred_family_discrepancy(pts, method))
            start = time.perf_counter()
            theirs = qmc.discrepancy(pts, method=method)
            t_scipy = time.perf_counter() - start
            line = (f"{method} discrepancy of {n} sobol points: samplab {t_ours:.4f} s, scipy "
                    f"{t_scipy:.2f} s ({t_scipy / t_ours:.0f}x), value {ours:.6e}, scipy's "
                    f"{abs(theirs - ours) / ours:.1e} relative from it")
            if n == 4096:
                exact = exactly_summed(pts, method)
                line += (f"; from the exactly summed form: samplab {abs(ours - exact):.0e}, "
                         f"scipy {abs(theirs - exact):.0e}")
            print(line)


def measured(args):
    """Wall time (s) and peak resident memory (MB) of one command in a fresh process:
    a small parent reads its only child's peak from RUSAGE_CHILDREN."""
    probe = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True, "
             "stdout=subprocess.DEVNULL); "
             "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", probe, *args], check=True, capture_output=True,
                         text=True).stdout
    return time.perf_counter() - start, int(out) / 2**10


def commands():
    """The two point-set commands (samples, analyse) at 65,536 points, as a user runs them."""
    samplab = [sys.executable, "-m", "analysis.cli"]
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "p.npy")
        subprocess.run(samplab + ["samples", "sobol-owen", "--n", "65536", "--format", "npy",
                                  "-o", path, "--seed", "1"], check=True, stdout=subprocess.DEVNULL)
        wall, peak = measured(samplab + ["analyse", path])
        print(f"samplab analyse, 65536 sobol-owen points: {wall:.1f} s, peak RSS {peak:.0f} MB"
              "   (targets < 15 s, < 500 MB; with scipy's O(n^2) L2 sums: 85 s, 650 MB)")
    wall, peak = measured(samplab + ["discrepancy", "sobol", "--n", "65536", "--trials", "2"])
    print(f"samplab discrepancy sobol --n 65536 --trials 2: {wall:.1f} s, peak RSS {peak:.0f} MB"
          "   (targets < 15 s, < 500 MB; with scipy's O(n^2) L2 sums: 139 s, 260 MB)")


if __name__ == "__main__":
    main()
