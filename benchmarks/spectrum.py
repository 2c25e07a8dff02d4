"""Mean periodogram of 64 jittered patterns of 1024 points on a 257 x 257 grid.

Peer, in the same run: the direct numpy sum of exp(-2 pi i k . x) over points for every
frequency, on the same patterns (timed on a few patterns and scaled per pattern, since
all 64 would take minutes). Prints both times, the ratio and the max difference. Run:
    python benchmarks/spectrum.py
"""

from __future__ import annotations

import time

import _path  # noqa: F401  (must precede the samplers import)
import numpy as np  # noqa: E402

import samplers  # noqa: E402
from analysis.spectrum import periodogram  # noqa: E402

N, TRIALS, K_MAX, DIRECT_PATTERNS = 1024, 64, 128, 2


def direct(points, k_max):
    k = np.arange(-k_max, k_max + 1, dtype=np.float64)
    out = np.empty((len(k), len(k)))
    for a, kx in enumerate(k):     # one frequency row at a time keeps memory small
        phase = -2 * np.pi * (kx * points[:, 0][None, :] + k[:, None] * points[:, 1][None, :])
        s = np.exp(1j * phase).sum(axis=1)
        out[a] = (s.real**2 + s.imag**2) / len(points)
    return out


def main():
    patterns = samplers.jittered(N, rng=0, batch=TRIALS)
    start = time.perf_counter()
    # the same chunking as mean_periodogram: 16 patterns at a time stay in cache
    fast = np.concatenate([periodogram(patterns[i:i + 16], K_MAX) for i in range(0, TRIALS, 16)])
    mean = fast.mean(axis=0)
    t_fast = time.perf_counter() - start
    start = time.perf_counter()
    slow = np.stack([direct(p, K_MAX) for p in patterns[:DIRECT_PATTERNS]])
    t_direct = (time.perf_counter() - start) / DIRECT_PATTERNS * TRIALS
    diff = np.abs(slow - fast[:DIRECT_PATTERNS]).max()
    print(f"{TRIALS} jittered patterns x {N} points, {2 * K_MAX + 1}^2 frequencies")
    print(f"samplab (matrix product): {t_fast:.2f} s   (target < 2 s)")
    print(f"direct numpy sum:         {t_direct:.1f} s   (timed on {DIRECT_PATTERNS} patterns, scaled)")
    print(f"ratio direct / samplab:   {t_direct / t_fast:.0f}x   (target > 20x)")
    print(f"max |difference|:         {diff:.2e}   (mean P at k != 0: {np.delete(mean.ravel(), mean.size // 2).mean():.4f})")


if __name__ == "__main__":
    main()
