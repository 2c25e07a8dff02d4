"""Padding: stratify groups of dimensions separately, then pair them at random."""

from __future__ import annotations

import numpy as np

from ._permutations import compiled_decode, permutation_draws, permutations_from_draws
from ._registry import resolve
from ._validate import as_generator, check_batch, check_int

PAIRINGS = ("shuffled", "identity")
#: the sampler that draws a group of dimensions a sampler does not take: a 2D-only
#: sampler (nqueens, multijitter, cmj, pmj02) draws a render's 1D time group as 1D
#: jittered, which is also each one's own 1D projection (one point per 1/n interval)
GROUP_FALLBACK = "jittered"


def group_samplers(sampler, groups):
    """One `SamplerInfo` per group of dimensions ``groups``: ``sampler`` (a `SamplerInfo`)
    where it takes the group's dimension, else `GROUP_FALLBACK`."""
    return [sampler if sampler.takes_dim(g) else resolve(GROUP_FALLBACK) for g in groups]


def random_orders(gen, count, n, *, compiled=False):
    """``count`` independent uniformly random permutations of 0 .. n-1, (count, n) int:
    one exact integer code each up to n = 20 (`samplers._permutations`), numpy's
    Fisher-Yates (`Generator.permuted`) above. ``compiled=True`` decodes the codes with
    `samplers.kernels` (the same permutations, for compiled consumers)."""
    draws = permutation_draws(gen, (count,), n)
    return compiled_decode(draws, n) if compiled else permutations_from_draws(draws, n)


def stratified_groups(n, groups, *, sampler="jittered", rng=None, pairing="shuffled", batch=None):
    """Samples whose groups of dimensions are stratified alone and paired at random.

    The lecture's "random class" (pbrt's padding): ``groups=(2, 2, 1)`` gives
    ``(n, 5)`` samples whose pixel pair, lens pair and time are each stratified by
    their own pattern, with the groups after the first reordered by independent,
    uniformly random permutations so that no group's stratum predicts another's.

    Parameters
    ----------
    n : int
        Samples per pattern, ``n >= 1``.
    groups : sequence of int
        Dimensions of each group, each ``>= 1``.
    sampler : str, callable or sequence of them, optional
        Sampler for every group, or one per group (names from `samplers.names`).
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`.
    pairing : {'shuffled', 'identity'}, optional
        'identity' keeps every group in its sampler's index order, which correlates
        the groups (jittered cell k meets cell k): the artefact to demonstrate.
    batch : int, optional
        Number of independent patterns; ``None`` returns one.

    Returns
    -------
    ndarray
        ``(n, sum(groups))`` float64 in [0, 1), or ``(batch, n, sum(groups))``.

    References
    ----------
    .. [1] M. Pharr, W. Jakob, G. Humphreys, "Physically Based Rendering", 4th ed.,
       section 8.5 (padded samples); P. Shirley, "Realistic Ray Tracing", 2000.

    Examples
    --------
    >>> stratified_groups(16, (2, 2, 1), rng=0).shape
    (16, 5)
    """
    n, batch = check_int(n, "n"), check_batch(batch)
    try:
        groups = tuple(groups)
    except TypeError:
        raise TypeError(f"groups must be a sequence of ints, got {groups!r}") from None
    if not groups:
        raise ValueError("groups must name at least one group of dimensions, got ()")
    groups = tuple(check_int(g, "groups[i]") for g in groups)
    if pairing not in PAIRINGS:
        raise ValueError(f"pairing must be one of {PAIRINGS}, got {pairing!r}")
    if isinstance(sampler, str) or callable(sampler):
        per_group = [sampler] * len(groups)
    else:
        per_group = list(sampler)
        if len(per_group) != len(groups):
            raise ValueError(f"sampler must be one sampler or one per group ({len(groups)}), "
                             f"got {len(per_group)}")
    per_group = [resolve(s) for s in per_group]
    gen = as_generator(rng)
    count = batch or 1
    points = np.empty((count, n, sum(groups)))
    draws = [lambda gen, count, n, dim, fn=entry: fn(n, dim, rng=gen, batch=count)
             for entry in per_group]
    permuted = [entry.permuted for entry in per_group]
    offset = 0
    for dim, part, order in padding_draws(gen, count, n, groups, draws, permuted, pairing):
        if order is not None:
            # Shuffle a contiguous copy in place: permuting a broadcast view returns a
            # Fortran-ordered array that makes everything after it several times slower.
            # One flat gather (np.take) is ~5x faster than take_along_axis here.
            order += (n * np.arange(count))[:, None]
            part = np.take(part.reshape(count * n, dim), order.ravel(), axis=0).reshape(count, n, dim)
        points[..., offset:offset + dim] = part
        offset += dim
    return points[0] if batch is None else points


def padding_draws(gen, count, n, groups, draws, permuted, pairing="shuffled", *, compiled=False):
    """Each group's draws and padding order, in the one order padding calls ``gen``.

    Yields ``(dim, draws[i](gen, count, n, dim), order)`` for group i: ``order`` the
    (count, n) permutations (`random_orders`) that reorder groups after the first when
    ``pairing`` is 'shuffled' and ``permuted[i]``, else None. `stratified_groups` (the
    sampler functions) and the renderer's compiled path (the `CompiledForm` draws) both
    draw through it, so the two see the same numbers from one generator.
    """
    for index, dim in enumerate(groups):
        part = draws[index](gen, count, n, dim)
        order = None
        if pairing == "shuffled" and index > 0 and permuted[index]:
            order = random_orders(gen, count, n, compiled=compiled)
        yield dim, part, order
