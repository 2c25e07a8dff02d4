"""Uniformly random permutations: one bounded integer each up to 20 elements, else
numpy's Fisher-Yates."""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

# 20! < 2**64 < 21!: a permutation of up to 20 elements is one 64-bit draw
CODED_MAX = 20


def permutation_draws(gen, shape, k):
    """What `permutations_from_draws` needs for ``shape`` permutations of range(k):
    for k <= 20 one integer in [0, k!) each (numpy's bounded integers are exactly
    uniform), else the permutations themselves (`Generator.permuted`)."""
    if k <= CODED_MAX:
        return gen.integers(0, math.factorial(k), size=shape, dtype=np.uint64)
    return shuffled_ranges(gen, shape, k)


def shuffled_ranges(gen, shape, k):
    """``shape`` permutations of range(k) by numpy's Fisher-Yates per slice
    (`Generator.permuted` draws its bounded integers without modulo bias), intp."""
    perms = np.empty(shape + (k,), dtype=np.intp)
    perms[...] = np.arange(k)
    return gen.permuted(perms, axis=-1, out=perms)


def permutations_from_draws(draws, k):
    """The permutations (``shape + (k,)``, intp) that `permutation_draws` stands for.

    A code r in [0, k!) is read in the mixed radix (k, k-1, ..., 2): its digits
    j_i = (r // (k (k-1) ... (i+2))) mod (i+1) drive Fisher-Yates (swap positions i and
    j_i for i = k-1 .. 1). The map from codes to permutations is one to one, so a
    uniform code gives a uniform permutation.
    """
    if k > CODED_MAX:
        return draws
    if k <= TABLED_MAX:               # every code's permutation, decoded once
        return _table(k)[draws.astype(np.intp)]
    return _decode(draws, k)


# up to 8 elements (40,320 permutations) a table lookup replaces k - 1 divisions a row
TABLED_MAX = 8


def _decode(draws, k):
    perms = np.empty(draws.shape + (k,), dtype=np.intp)
    perms[...] = np.arange(k)
    flat = perms.reshape(-1)
    rest = draws.reshape(-1).copy()
    start = np.arange(len(rest)) * k
    for i in range(k - 1, 0, -1):
        other = start + (rest % np.uint64(i + 1)).astype(np.intp)
        rest //= np.uint64(i + 1)
        held = flat[i::k].copy()
        flat[i::k] = flat[other]
        flat[other] = held
    return perms


@lru_cache(maxsize=None)
def _table(k):
    table = _decode(np.arange(math.factorial(k), dtype=np.uint64), k)
    table.setflags(write=False)
    return table


def random_permutations(gen, shape, k):
    """``shape`` independent uniformly random permutations of range(k), intp."""
    return permutations_from_draws(permutation_draws(gen, shape, k), k)


def compiled_decode(draws, k):
    """`permutations_from_draws` with the division loop compiled
    (`samplers.kernels.coded_permutations`, the same permutations) for 9 to 20
    elements, for the compiled forms."""
    if k > CODED_MAX or k <= TABLED_MAX:
        return permutations_from_draws(draws, k)
    from .kernels import coded_permutations

    return coded_permutations(draws.reshape(-1), k).reshape(draws.shape + (k,))
