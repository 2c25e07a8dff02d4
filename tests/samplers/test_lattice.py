"""Rank-1 lattices and Kronecker sequences (issue 28) against their definitions, published
values and closed forms written here from the papers, not from the samplers' code."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import samplers

# the first ten components of Cools, Kuo and Nuyens' (2006) embedded rule as printed in
# Nuyens' Magic Point Shop (exod2_base2_m20_CKN) and repeated in QMCPy and LDData
PUBLISHED_CKN = [1, 182667, 469891, 498753, 110745, 446247, 250185, 118627, 245333, 283199]
# Roberts (2018), "The unreasonable effectiveness of quasirandom sequences": R_2's alpha
PUBLISHED_R2 = [0.7548776662466927, 0.5698402909980532]


def _fibonacci(k):
    a, b = 1, 1
    for _ in range(k - 2):
        a, b = b, a + b
    return b


def test_the_generating_vector_is_the_published_one():
    assert list(samplers.generating_vector(1024, 10)) == PUBLISHED_CKN
    assert list(samplers.generating_vector(89, 2)) == [1, 55]
    assert np.allclose(samplers.kronecker_alpha(2), PUBLISHED_R2, rtol=0, atol=1e-15)
    assert samplers.kronecker_alpha(1)[0] == pytest.approx((math.sqrt(5) - 1) / 2, abs=1e-15)


@settings(max_examples=30, deadline=None)
@given(m=st.integers(0, 12), dim=st.integers(1, 10))
def test_an_unshifted_power_of_two_lattice_is_the_rule_j_z_over_n(m, dim):
    """The set {j z mod n / n : j < n} built with Python integers from the published z,
    in any order: the sampler's points in its radical-inverse order."""
    n = 1 << m
    points = samplers.lattice(n, dim, shift=None)
    expected = sorted(tuple((j * z) % n / n for z in PUBLISHED_CKN[:dim]) for j in range(n))
    assert sorted(map(tuple, points.tolist())) == expected
    # every prefix of 2^k points is the rule of 2^k points
    for k in range(m + 1):
        prefix = samplers.lattice(n, dim, shift=None)[:1 << k]
        assert np.array_equal(np.sort((prefix * (1 << k)).round(), axis=0),
                              np.sort(np.array([[(j * z) % (1 << k) for z in PUBLISHED_CKN[:dim]]
                                                for j in range(1 << k)], dtype=float), axis=0))


@pytest.mark.parametrize("k", range(3, 20))
def test_the_fibonacci_lattice_is_i_over_n_and_i_f_over_n(k):
    n, f = _fibonacci(k), _fibonacci(k - 1)
    points = samplers.lattice(n, 2, shift=None)
    expected = np.array([[i / n, (i * f % n) / n] for i in range(n)])
    assert np.allclose(points, expected, rtol=0, atol=2.0 ** -52)


def _dual_lattice_error(z, n, reach):
    """The unshifted rule's error for f(x) = prod_j (1 + 2 pi^2 B_2(x_j)), whose Fourier
    coefficients are prod_j r(h_j), r(0) = 1, r(h) = 1 / h^2: their sum over the nonzero
    dual lattice vectors h . z = 0 mod n (Sloan and Joe 1994, section 4.2). The last
    coordinate runs over a whole residue class c + n t in closed form,
    sum_t r(c + n t) = (pi / n)^2 / sin^2(pi c / n) (c != 0) or 1 + pi^2 / (3 n^2)
    (c = 0), at most 1 + pi^2 / n^2; the others over |h_j| <= reach, which leaves out
    less than 2 (d - 1) (1 + pi^2 / 3)^(d - 2) (1 + pi^2 / n^2) / reach (one coordinate
    beyond reach: sum_{|h| > reach} 1 / h^2 < 2 / reach; each other one sums to at most
    1 + 2 zeta(2))."""
    *head, last = (int(v) for v in z)
    inverse = pow(last, -1, n)
    grids = np.meshgrid(*[np.arange(-reach, reach + 1, dtype=np.int64)] * len(head), indexing="ij")
    h = np.stack([g.ravel() for g in grids], axis=1)
    with np.errstate(divide="ignore"):
        weight = np.prod(np.where(h == 0, 1.0, 1.0 / (h.astype(float) ** 2)), axis=1)
    c = (-(h @ np.array(head, dtype=np.int64)) * inverse) % n
    with np.errstate(divide="ignore"):
        inner = np.where(c == 0, 1.0 + math.pi ** 2 / (3 * n * n),
                         (math.pi / n) ** 2 / np.sin(math.pi * c / n) ** 2)
    # h = 0 itself is not summed: its term is r(0)^d = 1
    return float((weight * inner).sum() - 1.0)


def _bernoulli_product(points):
    x = np.asarray(points)
    return np.prod(1.0 + 2.0 * math.pi ** 2 * (x * x - x + 1.0 / 6.0), axis=-1)


@pytest.mark.parametrize("n, dim, z", [(13, 2, [1, 8]), (55, 2, [1, 34]), (64, 2, PUBLISHED_CKN[:2]),
                                       (1024, 2, PUBLISHED_CKN[:2]), (64, 3, PUBLISHED_CKN[:3])])
def test_the_rule_integrates_a_periodic_function_with_the_dual_lattice_error(n, dim, z):
    """The integral of the Bernoulli product is 1; the rule's error is the sum of its
    Fourier coefficients over the dual lattice (computed here from the published z and n
    alone, not from the points)."""
    error = _bernoulli_product(samplers.lattice(n, dim, shift=None)).mean() - 1.0
    reach = 10 ** 6 if dim == 2 else 1500
    tail = 2 * (dim - 1) * (1 + math.pi ** 2 / 3) ** (dim - 2) * (1 + math.pi ** 2 / n ** 2) / reach
    assert abs(error - _dual_lattice_error(z, n, reach)) <= tail + 1e-12


def test_a_shifted_lattice_integrates_periodic_smooth_functions_far_faster_than_n_to_the_minus_1():
    """RMSE over random shifts of the Bernoulli product in 2D at 64 .. 4096 points: the
    slope is about -2 (Korobov space, alpha = 2), against about -1.5 for scrambled Sobol
    and -1 for jittered."""
    counts = [64, 256, 1024, 4096]
    rmse = []
    for n in counts:
        errors = _bernoulli_product(samplers.lattice(n, 2, rng=1, batch=64)).mean(axis=1) - 1.0
        rmse.append(math.sqrt(np.mean(errors ** 2)))
    slope = np.polyfit(np.log(counts), np.log(rmse), 1)[0]
    assert slope < -1.7, (slope, rmse)
    # on a smooth function that is not periodic the lattice falls back to n^-1, and the
    # tent transform restores about n^-2 (Hickernell 2002)
    exact = math.pi / 4 * math.erf(1.0) ** 2
    for tent, bounds in ((False, (-1.2, -0.8)), (True, (-2.4, -1.7))):
        rmse = []
        for n in counts:
            points = samplers.lattice(n, 2, rng=1, batch=64, tent=tent)
            errors = np.exp(-(points ** 2).sum(-1)).mean(axis=1) - exact
            rmse.append(math.sqrt(np.mean(errors ** 2)))
        slope = np.polyfit(np.log(counts), np.log(rmse), 1)[0]
        assert bounds[0] < slope < bounds[1], (tent, slope)


def test_the_golden_kronecker_sequence_has_at_most_three_gap_lengths():
    """Steinhaus' three-distance theorem: n points i alpha mod 1 cut the circle into gaps
    of at most three lengths (the largest the sum of the other two when there are three)."""
    for n in (2, 3, 10, 55, 100, 1000, 4097):
        x = np.sort(samplers.kronecker(n, 1, shift=None)[:, 0])
        gaps = np.diff(np.concatenate([x, [x[0] + 1.0]]))
        lengths = np.unique(np.round(gaps, 9))
        assert len(lengths) <= 3, (n, lengths)
        if len(lengths) == 3:
            assert lengths[2] == pytest.approx(lengths[0] + lengths[1], abs=1e-8)


def test_shifts_are_uniform_exact_and_seeded():
    a = samplers.lattice(64, 3, rng=5, batch=200)
    b = samplers.lattice(64, 3, rng=5, batch=200)
    assert np.array_equal(a, b) and a.min() >= 0 and a.max() < 1
    # every pattern is the rule moved by one vector mod 1, exactly (53-bit fixed point)
    base = (samplers.lattice(64, 3, shift=None) * 2.0 ** 53).astype(np.uint64)
    fixed = (a * 2.0 ** 53).astype(np.uint64)
    moved = (fixed - fixed[:, :1] + base[0]) & np.uint64((1 << 53) - 1)
    assert all(np.array_equal(np.sort(m, axis=0), np.sort(base, axis=0)) for m in moved)
    # the first point is the shift: uniform (Kolmogorov-Smirnov)
    from scipy.stats import kstest

    assert kstest(a[:, 0, 0], "uniform").pvalue > 1e-3
    k = samplers.kronecker(100, 2, rng=3, batch=300)
    assert kstest(k[:, 7, 1], "uniform").pvalue > 1e-3


def test_the_tent_transform_and_bad_input():
    p = samplers.lattice(64, 2, rng=0, tent=True)
    q = samplers.lattice(64, 2, rng=0)
    assert np.allclose(p, np.minimum(1.0 - np.abs(2.0 * q - 1.0), samplers.ONE_MINUS))
    with pytest.raises(ValueError, match="shift must be one of"):
        samplers.lattice(16, shift="owen")
    with pytest.raises(ValueError, match="dim must be <= 32"):
        samplers.lattice(16, 33)
    with pytest.raises(ValueError, match="n must be <= 2\\^20"):
        samplers.lattice((1 << 20) + 1, 3)
    with pytest.raises(TypeError, match="tent must be True or False"):
        samplers.lattice(16, tent=1)
    assert samplers.info("lattice").accepts(_fibonacci(40))
    assert not samplers.info("lattice").accepts((1 << 20) + 1)


def test_the_audit_finds_a_lattice_a_lattice_and_kronecker_none():
    from analysis.audit import audit_sampler, lattice_closed_fraction

    for n in (64, 89, 256):
        report = audit_sampler("lattice", n, 2, replicates=8, slopes=False)
        claim = next(c for c in report["claims"] if c["claim"] == "lattice")
        assert claim["holds"] is True and report["lattice"] == 1.0
    report = audit_sampler("lattice", 100, 2, replicates=8, slopes=False)
    assert next(c for c in report["claims"] if c["claim"] == "lattice")["holds"] is None
    assert lattice_closed_fraction(samplers.kronecker(64, 2, rng=0)) < 0.9
    assert lattice_closed_fraction(samplers.uniform(64, 2, rng=0)) < 0.05
    assert samplers.check_form("lattice") is None and samplers.check_form("kronecker") is None
