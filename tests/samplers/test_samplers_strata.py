"""The defining stratification property of every sampler, checked exactly."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.stats import chisquare, qmc

import samplers
import samplers.families.nqueens
from samplers.families.nqueens import plain_conflicts, toroidal_conflicts
from samplers.families.qmc import _sobol_direction_numbers, scrambled_sobol_u32


def cells_of(points, counts):
    return np.floor(points * np.asarray(counts)).astype(np.int64)


def one_per_cell(points, counts):
    """Every cell of the grid with `counts` cells per axis holds exactly one point."""
    flat = np.ravel_multi_index(cells_of(points, counts).T, counts)
    return np.array_equal(np.sort(flat), np.arange(math.prod(counts)))


def brute_force_factors(n, dim):
    best = None
    def rec(rest, left, lo, acc):
        nonlocal best
        if left == 1:
            if rest >= lo:
                cand = tuple(acc + [rest])
                key = tuple(sorted(cand, reverse=True))
                if best is None or key < best[0]:
                    best = (key, cand)
            return
        for f in range(lo, rest + 1):
            if rest % f == 0:
                rec(rest // f, left - 1, f, acc + [f])
    rec(n, dim, 1, [])
    return tuple(sorted(best[1], reverse=True))


@pytest.mark.parametrize("dim", [1, 2, 3, 4])
def test_balanced_factors_against_brute_force(dim):
    for n in range(1, 130):
        assert samplers.balanced_factors(n, dim) == brute_force_factors(n, dim)


@given(n=st.integers(1, 300), dim=st.integers(1, 4), seed=st.integers(0, 2**32))
def test_jittered_one_point_per_cell(n, dim, seed):
    counts = samplers.balanced_factors(n, dim)
    for pattern in samplers.jittered(n, dim, rng=seed, batch=3):
        assert one_per_cell(pattern, counts)


def test_jittered_prime_degenerates_to_one_axis_and_explicit_strata():
    p = samplers.jittered(7, rng=0)
    assert one_per_cell(p, (7, 1))
    q = samplers.jittered(8, 4, rng=0, strata=(2, 2, 2, 1))
    assert one_per_cell(q, (2, 2, 2, 1))
    with pytest.raises(ValueError, match=r"strata must have dim=4 entries whose product is n=8"):
        samplers.jittered(8, 4, strata=(2, 2, 2, 2))


@given(n=st.integers(1, 300), seed=st.integers(0, 2**32))
def test_grid4d_cells(n, seed):
    counts = samplers.balanced_factors(n, 4)
    assert one_per_cell(samplers.grid4d(n, rng=seed), counts)
    if n == 16:
        assert counts == (2, 2, 2, 2)


@given(n=st.integers(1, 300), dim=st.integers(1, 5), seed=st.integers(0, 2**32))
def test_nrooks_every_dimension_has_one_point_per_interval(n, dim, seed):
    for pattern in samplers.nrooks(n, dim, rng=seed, batch=2):
        for axis in range(dim):
            assert np.array_equal(np.sort(cells_of(pattern[:, axis], n)), np.arange(n))


def test_nrooks_pairing_is_a_uniform_permutation():
    """All 3! = 6 pairings of dimension 1 against dimension 0 equally likely."""
    p = samplers.nrooks(3, rng=11, batch=30000)
    cells = cells_of(p[..., 1], 3)                     # dimension 0 is in stratum order
    codes = cells[:, 0] * 9 + cells[:, 1] * 3 + cells[:, 2]
    counts = np.bincount(codes, minlength=27)[[5, 7, 11, 15, 19, 21]]
    assert counts.sum() == 30000
    assert chisquare(counts).pvalue > 1e-3


@pytest.mark.parametrize("sampler", ["multijitter", "cmj"])
@given(n=st.integers(1, 300), seed=st.integers(0, 2**32))
def test_multijitter_both_grids(sampler, n, seed):
    m, q = samplers.balanced_factors(n, 2)
    for pattern in samplers.get(sampler)(n, rng=seed, batch=2):
        assert one_per_cell(pattern, (m, q))
        for axis in range(2):
            assert np.array_equal(np.sort(cells_of(pattern[:, axis], n)), np.arange(n))


def test_cmj_permutation_is_a_bijection_for_every_length():
    from samplers.families.cmj import permute
    for length in list(range(1, 70)) + [1000, 4097]:
        out = permute(np.arange(length, dtype=np.uint32), length, np.uint32(0x9E3779B9))
        assert np.array_equal(np.sort(out), np.arange(length))


def test_cmj_jitters_differ_although_pattern_zero_would_tie_them():
    from samplers.families.cmj import randfloat
    s = np.arange(16, dtype=np.uint32)
    zero = np.uint32(0)
    # Kensler's seeds p * constant all vanish at p = 0: x and y jitter coincide.
    assert np.array_equal(randfloat(s, zero * np.uint32(0xA399D265)),
                          randfloat(s, zero * np.uint32(0x711AD6A5)))
    p = samplers.cmj(16, rng=0, batch=500)
    jitter_x, jitter_y = (p[..., 0] * 16) % 1.0, (p[..., 1] * 16) % 1.0   # m = q = 4
    assert not np.any(np.all(np.isclose(jitter_x, jitter_y), axis=1))


@given(n=st.integers(1, 40), seed=st.integers(0, 2**32))
def test_nqueens_diagonal_conflicts_bounded_by_base(n, seed):
    if n in (2, 3):
        return
    base, bound = samplers.families.nqueens.nqueens_base(n)
    assert toroidal_conflicts(np.asarray(base)) == bound
    if math.gcd(n, 6) == 1:
        assert bound == 0
    for pattern in samplers.nqueens(n, rng=seed, batch=20):
        cells = cells_of(pattern, n)
        assert np.array_equal(np.sort(cells[:, 0]), np.arange(n))      # N-rooks rows
        assert np.array_equal(np.sort(cells[:, 1]), np.arange(n))      # and columns
        assert plain_conflicts(cells[:, 0], cells[:, 1]) <= bound


def test_nqueens_required_conflict_bounds_up_to_32():
    for n in [1] + list(range(4, 33)):
        bound = samplers.families.nqueens.nqueens_base(n)[1]
        assert bound == 0 if math.gcd(n, 6) == 1 else bound <= 4, (n, bound)


@pytest.mark.parametrize("n", [5, 8])
def test_nqueens_every_cell_equally_likely(n):
    """Corner cells included: a uniform pick among plain solutions fails this at n = 8."""
    p = samplers.nqueens(n, rng=3, batch=20000)
    cells = cells_of(p, n).reshape(-1, 2)
    counts = np.bincount(cells[:, 0] * n + cells[:, 1], minlength=n * n)
    assert chisquare(counts).pvalue > 1e-3
    assert abs(counts[0] / 20000 - 1 / n) < 4 * math.sqrt((1 / n) * (1 - 1 / n) / 20000)


def elementary_intervals_ok(points, m):
    """(0, m, 2)-net: every elementary interval of area 2**-m holds one point."""
    ints = np.floor(points * 2**m).astype(np.int64)
    for a in range(m + 1):
        cx, cy = ints[:, 0] >> (m - a), ints[:, 1] >> a
        if not np.array_equal(np.sort(cx * 2**(m - a) + cy), np.arange(2**m)):
            return False
    return True


@pytest.mark.parametrize("m", [0, 1, 2, 4, 6, 8])
def test_sobol_is_a_net_in_one_pattern_and_in_batches(m):
    assert elementary_intervals_ok(samplers.sobol(2**m, rng=m), m)
    for pattern in samplers.sobol(2**m, rng=m, batch=16):
        assert elementary_intervals_ok(pattern, m)


@pytest.mark.parametrize("n", [1, 2, 3, 12, 16, 33, 256])
def test_batched_sobol_scramble_reduces_to_scipys_unscrambled_points(n):
    """Identity matrices and zero shift leave scipy's own points, bit for bit."""
    import warnings
    dim, bits = 3, max((n - 1).bit_length(), 1)
    diagonal = (np.uint64(1) << (np.uint64(31) - np.arange(bits, dtype=np.uint64))).astype(np.uint32)
    columns = np.broadcast_to(diagonal, (2, dim, bits))
    shift = np.zeros((2, 1, dim), np.uint32)
    out = scrambled_sobol_u32(n, _sobol_direction_numbers(dim, bits), columns, shift)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = qmc.Sobol(dim, scramble=False, bits=32).random(n)
    assert np.array_equal(out[0] / 2.0**32, ref) and np.array_equal(out[1] / 2.0**32, ref)


def test_sobol_non_power_of_two_leaks_no_warning():
    samplers.sobol(10, rng=0)          # filterwarnings=error would fail here
    samplers.sobol(10, rng=0, batch=2)


@pytest.mark.parametrize("batched", [False, True])
def test_halton_prefixes_are_stratified_in_each_base(batched):
    patterns = samplers.halton(27, 2, rng=5, batch=50) if batched else \
        np.stack([samplers.halton(27, 2, rng=s) for s in range(50)])
    for pattern in patterns:
        for axis, base in enumerate((2, 3)):
            k = 1
            while base**k <= 27:
                cells = cells_of(pattern[: base**k, axis], base**k)
                assert np.array_equal(np.sort(cells), np.arange(base**k))
                k += 1


def test_batched_halton_matches_scipys_scramble_in_distribution():
    """The variance of an integral estimate agrees between scipy's engine and a batch."""
    f = lambda p: np.exp(p[..., 0] * p[..., 1]).mean(axis=-1)
    ours = f(samplers.halton(20, 2, rng=1, batch=3000))
    scipys = f(np.stack([qmc.Halton(2, scramble=True, rng=s).random(20) for s in range(3000)]))
    exact = 1.3179021514544038     # integral of exp(xy) over the unit square
    for est in (ours, scipys):
        assert abs(est.mean() - exact) < 4 * est.std() / math.sqrt(len(est))
    assert 0.85 < ours.var() / scipys.var() < 1.15


@given(n=st.integers(1, 120), seed=st.integers(0, 2**32))
def test_poisson_exactly_n_points_well_spread(n, seed):
    p = samplers.poisson(n, rng=seed)
    assert p.shape == (n, 2)
    if n > 1:
        from scipy.spatial.distance import pdist
        d_hex = math.sqrt(2 / (math.sqrt(3) * n))
        # Radius shrinks by at most a few 10 % steps, never to random-like clumping.
        assert pdist(p).min() > 0.4 * d_hex


def test_the_stored_nqueens_bases_are_what_the_search_returns():
    """samplers/data/nqueens_bases.npz caches the seeded search for the common counts
    (0.3-3 s each); the cheap ones are recomputed here, every one is checked."""
    from samplers.families.nqueens import TABLE_COUNTS, _search, _stored_bases, toroidal_conflicts

    stored = _stored_bases()
    assert sorted(stored) == list(TABLE_COUNTS)
    for n in (32, 36):
        assert np.array_equal(stored[n], _search(n)), n
    for n, perm in stored.items():
        assert sorted(perm.tolist()) == list(range(n))
        # the search stops at 2 conflicts (3 for multiples of 3) or its step budget
        assert toroidal_conflicts(perm) <= max(3, n // 8), n
    assert samplers.families.nqueens.nqueens_base(256)[0].tolist() == stored[256].tolist()
