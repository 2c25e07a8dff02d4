"""Hash-based Owen scrambling: the nested structure, nets, and the smooth-integrand rate."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.special import erf

import samplers
from analysis.convergence import convergence
from samplers.families.owen import reverse_bits, sobol_base

from test_samplers_strata import elementary_intervals_ok


@given(x=st.integers(0, 2**32 - 1), k=st.integers(0, 32), seed=st.integers(0, 2**32 - 1),
       noise=st.integers(0, 2**32 - 1))
def test_nested_scramble_keeps_shared_leading_digits_shared(x, k, seed, noise):
    """Two numbers with the same k leading bits map to two with the same k leading bits,
    and the map is a bijection on the leading k bits (a nested uniform scramble)."""
    mask = ((1 << 32) - 1) ^ ((1 << (32 - k)) - 1) if k else 0
    y = (x & mask) | (noise & ~mask & 0xFFFFFFFF)
    a, b = samplers.nested_uniform_scramble(np.array([x, y], dtype=np.uint32), np.uint32(seed))
    assert (int(a) & mask) == (int(b) & mask)


def test_nested_scramble_permutes_every_digit_prefix():
    for k in (1, 4, 10):
        prefixes = (np.arange(2**k, dtype=np.uint64) << np.uint64(32 - k)).astype(np.uint32)
        out = samplers.nested_uniform_scramble(prefixes, np.uint32(12345)) >> np.uint32(32 - k)
        assert np.array_equal(np.sort(out), np.arange(2**k))
    x = np.arange(1000, dtype=np.uint32)
    assert np.array_equal(reverse_bits(reverse_bits(x)), x)


@pytest.mark.parametrize("m", [0, 2, 5, 8])
def test_every_pattern_is_a_net(m):
    for pattern in samplers.sobol_owen(2**m, rng=m, batch=12):
        assert elementary_intervals_ok(pattern, m)


def test_smooth_integrand_variance_falls_like_n_to_the_minus_three():
    """RMSE slope near -1.5 on the Gaussian (measured -1.45 [-1.48, -1.43] for
    n = 16 .. 4096: the log^(s-1) N factor of the variance flattens it at finite n)."""
    result = convergence("gaussian", ["sobol-owen", "jittered"], [2**k for k in range(4, 13)],
                         200, rng=1)
    owen = result["samplers"]["sobol-owen"]
    assert -1.7 < owen["slope"] < -1.40          # Burley's constants gave -1.36
    assert owen["slope_ci"][1] < result["samplers"]["jittered"]["slope_ci"][0]


@pytest.mark.slow
def test_the_shipped_sobol_table_is_scipys():
    """samplers/data/sobol_directions.npy spares a render the scipy.stats import; it must
    hold exactly scipy's direction numbers."""
    import samplers.families.qmc as qmc

    table = qmc._direction_table()
    assert table.shape == (qmc._TABLE_DIMS, qmc._TABLE_BITS) and table.dtype == np.uint32
    assert np.array_equal(table, qmc.scipy_direction_numbers(qmc._TABLE_DIMS, qmc._TABLE_BITS))
    # and, independently of scipy's own table, v_k read off its points (gray order)
    from scipy.stats import qmc as scipy_qmc
    points = scipy_qmc.Sobol(32, scramble=False, bits=32).random_base2(20) * 2.0**32
    assert np.array_equal(points[2 ** np.arange(1, 21) - 1].T.astype(np.uint32), table[:, :20])
    # beyond the table, scipy itself
    assert np.array_equal(qmc._sobol_direction_numbers(40, 6), qmc.scipy_direction_numbers(40, 6))


def test_a_wide_zsobol_image_does_not_generate_two_to_the_bits_points():
    """A 16384-wide image at 1 spp needs 28-bit indices: the direction numbers come from
    the shipped table, not from 2^28 scipy points (4 GiB; the hypothesis test of the
    screen forms found it by running out of memory)."""
    import tracemalloc

    import samplers

    tracemalloc.start()
    pixels = [[0, 0], [16383, 1], [9000, 1]]
    points = samplers.zsobol_joint(1, 5, rng=0, batch=3, pixels=pixels, resolution=(16384, 2))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert points.shape == (3, 1, 5) and peak < 20e6
    assert np.array_equal(points, samplers.info("zsobol-joint").compiled.points(
        np.random.default_rng(0), 3, 1, 5, pixels=np.array(pixels), resolution=(16384, 2)))


def test_an_owen_sobol_render_does_not_import_scipy_stats():
    import subprocess
    import sys

    code = ("import sys, raytrace; raytrace.render('rect-defocus', 'sobol-owen', 4, rng=0); "
            "raytrace.render('rect-defocus', 'pmj02', 4, rng=0); "
            "print('scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr


def owen_by_definition(digits, gen):
    """Owen's nested uniform scramble as he defines it, written for this test: every
    node of every pattern's and dimension's binary digit tree flips the next digit by
    its own fair coin from ``gen``. ``digits``: uint32 (patterns, n, dim)."""
    x = digits.astype(np.uint64)
    out = x.copy()
    tree = np.arange(x.shape[0] * x.shape[2], dtype=np.uint64).reshape(x.shape[0], 1, x.shape[2])
    assert tree.size < 2**31
    for depth in range(32):
        prefix = x >> np.uint64(32 - depth) if depth else np.zeros_like(x)
        # a node: its tree (31 bits) and the depth leading digits of the points in it
        nodes = np.unique(((tree << np.uint64(32)) | prefix).ravel(), return_inverse=True)[1]
        nodes = nodes.reshape(x.shape)
        coins = gen.integers(0, 2, size=int(nodes.max()) + 1, dtype=np.uint64)
        out ^= coins[nodes] << np.uint64(31 - depth)
    return out.astype(np.uint32) * (1.0 / 2.0**32)


def integrands():
    """Test integrands on the unit square with their exact integrals (name: (f, I))."""
    s = 0.15 * np.sqrt(2.0)
    gauss = np.pi * 0.15**2 / 2 * np.prod([erf((1 - c) / s) + erf(c / s) for c in (0.4, 0.55)])
    return {
        "gaussian": (lambda u: np.exp(-((u[..., 0] - 0.4) ** 2 + (u[..., 1] - 0.55) ** 2) / (2 * 0.15**2)), gauss),
        "slanted edge": (lambda u: (u[..., 0] + u[..., 1] < 0.9).astype(float), 0.405),
        "x edge": (lambda u: (u[..., 0] < 0.37).astype(float), 0.37),
        "polynomial": (lambda u: u[..., 0] * u[..., 1] ** 2, 1.0 / 6.0),
        "disk": (lambda u: ((u[..., 0] - 0.5) ** 2 + (u[..., 1] - 0.45) ** 2 < 0.09).astype(float), 0.09 * np.pi),
    }


def z_scores(a, b):
    """Column by column, z of the difference of the means of two samples (rows)."""
    a, b = np.asarray(a), np.asarray(b)
    return (a.mean(0) - b.mean(0)) / np.sqrt(a.var(0, ddof=1) / len(a) + b.var(0, ddof=1) / len(b))


def _variance_z_scores(points, reference, names=("gaussian", "slanted edge", "polynomial", "disk")):
    """Per integrand, z of the difference of the mean squared errors of two sets of
    patterns (patterns, n, 2)."""
    table = integrands()
    return {name: float(z_scores((table[name][0](points).mean(1) - table[name][1]) ** 2,
                                 (table[name][0](reference).mean(1) - table[name][1]) ** 2))
            for name in names}


def _burley_scramble(x, seed):
    """The constants samplab used before (Burley 2020's), kept to show the test's power."""
    x = reverse_bits(x) + seed
    for c in (0x6C50B47C, 0xB82F1E52, 0xC7AFE638, 0x8D22F6E6):
        x ^= x * np.uint32(c)
    return reverse_bits(x) * (1.0 / 2.0**32)


@pytest.mark.slow
@pytest.mark.parametrize("n", [2, 4, 8, 16, 64])
def test_scrambled_sobol_errors_are_those_of_owens_scramble(n):
    """The variance of sobol-owen's estimates equals that of Owen's scramble by
    definition on smooth, edge and disk integrands (any (0, m, 2)-net scrambled his way
    has the same variance, so this is the scramble's test, not the net's)."""
    patterns = 6000
    gen = np.random.default_rng(n)
    digits = np.broadcast_to(sobol_base(n, 2)[0], (patterns, n, 2)).copy()
    reference = owen_by_definition(digits, gen)
    z = _variance_z_scores(samplers.sobol_owen(n, 2, rng=n, batch=patterns), reference)
    assert all(abs(v) < 4.5 for v in z.values()), z
    if n in (8, 16, 64):
        seeds = gen.integers(0, 2**32, size=(patterns, 1, 2), dtype=np.uint64).astype(np.uint32)
        z_burley = _variance_z_scores(_burley_scramble(digits, seeds), reference)
        assert max(abs(v) for v in z_burley.values()) > 8, z_burley
