"""Point-set metrics against public peers measured in the same run.

- PCF of 4096 and 65,536 points (samplab's cKDTree counts) against an O(N^2) numpy
  pair-distance histogram (4096 points only: 65,536 would need 17 GB);
- exact periodogram against the direct sum (see benchmarks/spectrum.py for the full one);
- L2-star discrepancy of 65,536 points (samplab's sort-and-Fenwick form) against
  scipy.stats.qmc.discrepancy's pairwise sum, and the exact star discrepancy of
  65,536 points (target < 10 s) with its peak memory;
- sobol-owen and pmj02, 65,536 points (UTK's pmj02: 138 s, 1.1 GB, issue 9);
- PSA's effective Nyquist and oscillation of 4096 points (periodogram to 6 sqrt(N)).
Run:
    python benchmarks/pointset.py
"""

from __future__ import annotations

import resource
import time


def main():
    import _path  # noqa: F401  (must precede the samplers import)
    import numpy as np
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
    print(f"exact star discrepancy of 65536 points: {t:.2f} s (target < 10 s), peak RSS grew "
          f"{grown:.0f} MB (the rank grid took 32 GB)")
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


if __name__ == "__main__":
    main()
