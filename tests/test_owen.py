"""Hash-based Owen scrambling: the nested structure, nets, and the smooth-integrand rate."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

import samplers
from analysis.convergence import convergence
from samplers._owen import reverse_bits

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
    """RMSE slope near -1.5 on the Gaussian (measured -1.36 [-1.40, -1.32] for
    n = 16 .. 4096: the log^(s-1) N factor of the variance flattens it at finite n)."""
    result = convergence("gaussian", ["sobol-owen", "jittered"], [2**k for k in range(4, 13)],
                         200, rng=1)
    owen = result["samplers"]["sobol-owen"]
    assert -1.7 < owen["slope"] < -1.25
    assert owen["slope_ci"][1] < result["samplers"]["jittered"]["slope_ci"][0]


def test_the_shipped_sobol_table_is_scipys():
    """samplers/data/sobol_directions.npy spares a render the scipy.stats import; it must
    hold exactly scipy's direction numbers."""
    import samplers._qmc as qmc

    table = qmc._direction_table()
    assert table.shape == (qmc._TABLE_DIMS, qmc._TABLE_BITS) and table.dtype == np.uint32
    assert np.array_equal(table, qmc.scipy_direction_numbers(qmc._TABLE_DIMS, qmc._TABLE_BITS))
    # beyond the table, scipy itself
    assert np.array_equal(qmc._sobol_direction_numbers(40, 6), qmc.scipy_direction_numbers(40, 6))


def test_an_owen_sobol_render_does_not_import_scipy_stats():
    import subprocess
    import sys

    code = ("import sys, raytrace; raytrace.render('rect-defocus', 'sobol-owen', 4, rng=0); "
            "raytrace.render('rect-defocus', 'pmj02', 4, rng=0); "
            "print('scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr
