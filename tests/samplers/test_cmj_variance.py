"""cmj's slope on smooth integrands settled by a closed form (issue 28, part 4).

Kensler's correlated multi-jittering (Pixar memo 13-01, listing 6) places sample
s = i + m j of an m x m pattern at x = (pi(i) + (sigma(j) + u) / m) / m,
y = (s + v) / m^2, with ONE permutation pi of the columns and one sigma of the
sub-columns shared by every row. For f = x y the estimate is then
    (sum_i pi(i) i + sum_j sigma(j) j) / m^4 + constants + O(N^-3 / 2) noise,
and a uniform random permutation has Var(sum_i pi(i) i) = S^2 / (m - 1) with
S = sum_i (i - mean)^2 = m (m^2 - 1) / 12 (the variance of a linear permutation
statistic). So Var = (m^2 - 1)^2 / (72 (m - 1) m^6), about 1 / (72 N^1.5): an RMSE
slope of -3/4, where multi-jittering's independent shuffles give -1.
"""

from __future__ import annotations

import numpy as np
import pytest

import samplers


def predicted_variance(m):
    return (m * m - 1) ** 2 / (72 * (m - 1) * m ** 6)


@pytest.mark.parametrize("m", [8, 16])
def test_cmj_variance_on_xy_is_the_permutation_statistics(m):
    points = samplers.cmj(m * m, rng=m, batch=20000)
    estimates = (points[..., 0] * points[..., 1]).mean(-1)
    assert abs(estimates.mean() - 0.25) < 4 * estimates.std() / np.sqrt(estimates.size)
    # 20,000 estimates: the variance is known to about 1 % (one SE)
    assert estimates.var(ddof=1) / predicted_variance(m) == pytest.approx(1.0, abs=0.04)


def test_the_closed_form_gives_slope_minus_three_quarters_and_multijitter_is_below_it():
    m = np.array([8, 16, 32, 64])
    slope = np.polyfit(np.log(m * m), 0.5 * np.log(predicted_variance(m)), 1)[0]
    assert slope == pytest.approx(-0.75, abs=0.02)
    p = samplers.multijitter(256, 2, rng=0, batch=4000)
    assert (p[..., 0] * p[..., 1]).mean(-1).var() < predicted_variance(16) / 5
