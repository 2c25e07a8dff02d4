"""Error bars whose coverage is measured (issue 28, part 3).

Oracles: scipy's own Student-t interval; a bootstrap-t written here as a loop over
columns and resamples from the textbook definition; Student's theorem (a t interval of
normal replicates covers with probability exactly the level, at every R >= 2); Hall's
result that bootstrap-t corrects the t interval's skewness error; closed-form integrals
of the L'Ecuyer et al. functions checked by one-dimensional quadrature.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, stats

from analysis.integrands import INTEGRANDS
from analysis.intervals import (bootstrap_t_interval, covers, grouped, interval_coverage,
                                t_interval)
from samplab_runner import samplab as _samplab


@settings(max_examples=40, deadline=None)
@given(r=st.integers(2, 30), columns=st.integers(1, 6), level=st.floats(0.5, 0.99),
       seed=st.integers(0, 2**32 - 1))
def test_the_t_interval_is_scipys(r, columns, level, seed):
    x = np.random.default_rng(seed).normal(size=(r, columns)) * 3.0 + 1.0
    low, high = t_interval(x, level)
    want = stats.t.interval(level, r - 1, loc=x.mean(0), scale=stats.sem(x, axis=0))
    np.testing.assert_allclose(low, want[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(high, want[1], rtol=1e-12, atol=1e-12)


def _bootstrap_t_loop(x, indices, level):
    """Bootstrap-t from its definition, one column and one resample at a time."""
    r, b = len(x), len(indices)
    alpha = (1 - level) / 2
    out = []
    for column in x.T:
        mean, se = column.mean(), column.std(ddof=1) / math.sqrt(r)
        ts = []
        for rows in indices:
            resample = column[rows]
            m, s = resample.mean(), resample.std(ddof=1) / math.sqrt(r)
            if s > 1e-14 * (1 + abs(mean)):
                ts.append((m - mean) / s)
            elif abs(m - mean) <= 1e-14 * (1 + abs(mean)):
                ts.append(0.0)
            else:
                ts.append(math.copysign(math.inf, m - mean))
        ts.sort()
        q_lo = ts[int(math.floor((b + 1) * alpha)) - 1]
        q_hi = ts[int(math.ceil((b + 1) * (1 - alpha))) - 1]
        out.append((mean - q_hi * se, mean - q_lo * se) if se > 0 else (mean, mean))
    return np.array(out).T


@settings(max_examples=25, deadline=None)
@given(r=st.integers(2, 12), columns=st.integers(1, 5), seed=st.integers(0, 2**32 - 1),
       ties=st.booleans())
def test_bootstrap_t_is_the_definition(r, columns, seed, ties):
    gen = np.random.default_rng(seed)
    x = gen.exponential(size=(r, columns))
    if ties:                        # few distinct values: resamples with se* = 0 are common
        x = np.round(x * 2) / 2
    indices = gen.integers(0, r, (199, r))
    low, high = bootstrap_t_interval(x, 0.9, resamples=indices)
    want_low, want_high = _bootstrap_t_loop(x, indices, 0.9)
    np.testing.assert_allclose(low, want_low, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(high, want_high, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("r", [2, 3, 5, 10])
def test_t_intervals_of_normal_replicates_cover_at_the_level(r):
    x = np.random.default_rng(r).normal(size=(r, 40000))
    got = interval_coverage(x, 0.0, methods=("t",))["t"]
    assert abs(got - 0.95) < 5 * math.sqrt(0.95 * 0.05 / 40000), got


def test_bootstrap_t_corrects_the_skewed_t_interval():
    # exponential replicates, R = 10: the t interval under-covers (about 0.90); the
    # studentized bootstrap is second-order accurate and comes much closer to 0.95
    x = np.random.default_rng(7).exponential(size=(10, 20000))
    c = interval_coverage(x, 1.0, rng=8)
    assert c["t"] < 0.92
    assert c["bootstrap-t"] > c["t"] + 0.025
    assert abs(c["bootstrap-t"] - 0.95) < 0.02


def test_all_equal_replicates_cover_only_an_exact_hit():
    x = np.full((6, 3), 0.25)
    c = interval_coverage(x, np.array([0.25, 0.25 + 1e-15, 0.3]), rng=0)
    assert c["t"] == c["bootstrap-t"] == pytest.approx(2 / 3)
    assert c["constant"] == 1.0 and c["constant_missed"] == pytest.approx(1 / 3)
    # the mean of equal values can differ from them in the last bit: still width 0
    x = np.full((7, 1), 0.1 + 0.2)
    low, high = t_interval(x)
    assert low[0] == high[0]


def test_grouped_makes_disjoint_consecutive_groups():
    g = grouped(np.arange(10), 3)
    assert g.shape == (3, 3)
    assert sorted(g.ravel().tolist()) == list(range(9))
    assert g[:, 1].tolist() == [3, 4, 5]
    with pytest.raises(ValueError, match="replicates=4 needs at least 4 trials"):
        grouped(np.arange(3), 4)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="R >= 2 replicates"):
        t_interval([1.0])
    with pytest.raises(ValueError, match="level must be"):
        t_interval([1.0, 2.0], level=95)
    with pytest.raises(ValueError, match="resamples"):
        bootstrap_t_interval([1.0, 2.0], resamples=np.zeros((5, 2), int))
    with pytest.raises(ValueError, match="methods must be from"):
        interval_coverage([[1.0], [2.0]], 0.0, methods=("bca",))
    assert covers(0.0, 1.0, 1.0 + 1e-13) and not covers(0.0, 1.0, 1.0 + 1e-9)


def _normal_expectation(g):
    density = stats.norm.pdf
    return integrate.quad(lambda z: g(z) * density(z), -40.0, 40.0, limit=400, points=[1.0])[0]


def test_the_lnot_functions_integrate_to_zero():
    # z = sum_j Phi^-1(u_j) / 2 over four uniforms is standard normal: each function's
    # integral is a 1D normal expectation, computed here by quadrature
    assert _normal_expectation(lambda z: float(z >= 1.0)) == pytest.approx(stats.norm.sf(1.0))
    shift = INTEGRANDS["ind-sum-normal"].function(np.full((1, 4), 0.5))[0]
    assert shift == pytest.approx(-stats.norm.sf(1.0), abs=1e-15)   # z = 0: 0 - Phi(-1)
    eta = _normal_expectation(lambda z: math.sinh(z - 1.0))
    ridge = INTEGRANDS["ridge-johnson-su"].function(np.full((1, 4), 0.5))[0]
    assert ridge == pytest.approx(math.sinh(-1.0) - eta, rel=1e-9)
    assert integrate.quad(lambda u: u * math.exp(u), 0, 1)[0] == pytest.approx(1.0)
    for name in ("sum-ueu", "ind-sum-normal", "ridge-johnson-su"):
        f = INTEGRANDS[name].function
        x = np.random.default_rng(3).random((1, 2**18, 4))
        values = f(x)[0]
        assert INTEGRANDS[name].exact == 0.0
        assert abs(values.mean()) < 5 * values.std() / math.sqrt(values.size), name


@pytest.fixture(scope="module")
def study():
    from analysis.studies.coverage import coverage_study

    return coverage_study("sum-ueu", None, ["sobol-owen", "uniform"], n=64,
                          per_interval=(2, 4, 16), intervals=300, rng=5)


def test_randomised_replicates_cover_and_the_controls_fail(study):
    curves = study["integrand"]["curves"]
    se = math.sqrt(0.95 * 0.05 / 300)
    for spec in ("sobol-owen", "uniform"):
        for got in curves[spec]["t"]:
            assert abs(got - 0.95) < 4.5 * se, (spec, curves[spec]["t"])
    assert max(curves["unscrambled"]["t"]) == 0.0            # every replicate the same set
    assert curves["unscrambled"]["constant_missed"] == [1.0, 1.0, 1.0]
    shared = curves["shared-scramble"]["t"]
    assert shared[2] < 0.8 and shared[2] < shared[0]          # worse as R grows
    # bootstrap-t at R = 2 has no finite order statistics: it never misses
    assert curves["sobol-owen"]["bootstrap_t"][0] == 1.0


def test_scene_coverage_counts_pixels_and_zero_width_misses():
    from analysis.studies.coverage import coverage_study
    from raytrace import load_scene

    from analysis.cli._options import with_resolution

    scene = with_resolution(load_scene("checker-tilted"), "12x8")
    result = coverage_study(None, scene, ["jittered"], spp=4, per_interval=(2, 8), trials=16,
                            rng=1, controls=())
    curve = result["scene"]["curves"]["jittered"]
    assert curve["intervals"] == [96 * 8, 96 * 2]
    # a pixel interval cannot hold a value its R all-equal replicates missed
    for t, missed in zip(curve["t"], curve["constant_missed"]):
        assert t <= 1 - missed + 1e-12
    assert curve["constant_missed"][0] > curve["constant_missed"][1]


def test_table_rows_carry_the_pixel_coverage():
    from analysis.table import error_table

    result = error_table("checker-tilted", ["jittered"], [4], trials=4, workers=1)
    row = result["rows"][0]
    assert 0.0 < row["t_coverage"] <= 1.0 and 0.0 < row["bootstrap_t_coverage"] <= 1.0
    assert 0.0 <= row["constant_missed"] <= row["constant_pixels"] <= 1.0


def test_convergence_reports_coverage_per_count():
    from analysis.convergence import convergence

    r = convergence("gaussian", ["sobol-owen"], counts=(16, 32, 64), trials=32, replicates=4,
                    rng=0)
    curve = r["samplers"]["sobol-owen"]
    assert curve["intervals"] == [8, 8, 8] and r["replicates"] == 4
    assert all(0.0 <= c <= 1.0 for c in curve["t_coverage"])
    with pytest.raises(ValueError, match="replicates must be at most trials"):
        convergence("gaussian", ["uniform"], counts=(16, 32, 64), trials=4, replicates=8)


@pytest.mark.slow
def test_samplab_coverage_writes_the_chart_and_the_curves(tmp_path):
    out = _samplab("coverage", "--samplers", "jittered", "--per-interval", "2,4",
                   "--intervals", "40", "-n", "16", "--spp", "4", "--resolution", "8x6",
                   "-o", str(tmp_path / "c.png"), "--data", str(tmp_path / "c.json"))
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "c.png").stat().st_size > 10000
    data = json.loads((tmp_path / "c.json").read_text())
    assert set(data["integrand"]["curves"]) == {"jittered", "unscrambled", "shared-scramble"}
    assert "| jittered |" in out.stdout and "R=4" in out.stdout


def test_samplab_coverage_format_json_prints_the_curves_as_strict_json(tmp_path):
    out = _samplab("coverage", "--samplers", "jittered", "--per-interval", "2,4",
                   "--intervals", "20", "-n", "16", "--only", "integrand", "--no-controls",
                   "-o", str(tmp_path / "c.png"), "--format", "json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout, parse_constant=lambda name: pytest.fail(f"{name} in JSON"))
    assert data["per_interval"] == [2, 4] and set(data["integrand"]["curves"]) == {"jittered"}


@pytest.mark.parametrize("argv, message", [
    (["--per-interval", "1,4"], "per_interval"),
    (["--per-interval", "4", "--trials", "2"], "trials must be at least the largest R"),
    (["--only", "integrand", "--resolution", "8x8"], "--resolution is for the scene"),
    (["--samplers", "nosuch"], "nosuch"),
])
def test_samplab_coverage_refuses_bad_input_in_one_line(tmp_path, argv, message):
    out = _samplab("coverage", *argv, "-o", str(tmp_path / "c.png"))
    assert out.returncode == 2
    assert len(out.stderr.strip().splitlines()) == 1 and message in out.stderr, out.stderr
    assert not (tmp_path / "c.png").exists()


# L'Ecuyer, Nakayama, Owen and Tuffin's pools (github.com/pierrelecuyer/rqmc-samples-wsc23,
# RepsRQMC/SumUeU-4-Sob-{NUS,LMS}-8-10000.dat: 10,000 estimates each by SSJ, n = 2^8,
# d = 4): their variance and excess kurtosis, and the coverage at R = 20 of 20,000
# intervals drawn from each pool by `pool_coverage` (seed 1)
SSJ_POOLS = {"sobol-owen": {"variance": 1.7892748580756112e-07, "excess_kurtosis": -0.123,
                            "t": 0.950, "bootstrap_t": 0.952},
             "sobol": {"variance": 1.6786602761302453e-07, "excess_kurtosis": 27.94,
                       "t": 0.985, "bootstrap_t": 0.876}}


@pytest.mark.parametrize("sampler", list(SSJ_POOLS))
def test_samplabs_rqmc_estimates_match_the_peer_librarys_pools(sampler):
    from analysis.studies.coverage import pool_coverage

    import samplers

    peer = SSJ_POOLS[sampler]
    f = INTEGRANDS["sum-ueu"].function
    points = samplers.get(sampler)(256, 4, rng=np.random.SeedSequence(2023), batch=10000)
    mine = pool_coverage(f(points).mean(-1), per_interval=(20,), rng=1)
    # two variances of 10,000 estimates: the log ratio's SE is about 0.02 for light
    # tails, sqrt(2 (2 + kurtosis) / 10^4) = 0.08 at the LMS estimates' kurtosis of 28
    tolerance = 0.08 if peer["excess_kurtosis"] < 1 else 0.25
    assert abs(math.log(mine["variance"] / peer["variance"])) < tolerance
    if peer["excess_kurtosis"] < 1:
        assert abs(mine["excess_kurtosis"]) < 0.5
    else:                               # the linear matrix scramble's heavy tail, in both
        assert mine["excess_kurtosis"] > 10
    assert mine[20]["t"] == pytest.approx(peer["t"], abs=0.015)
    assert mine[20]["bootstrap_t"] == pytest.approx(peer["bootstrap_t"], abs=0.025)


def test_the_commands_defaults_are_the_studys():
    # the parser spells them from the numpy-free analysis.defaults
    from analysis.cli import coverage as command
    from analysis.studies import coverage as study

    assert [int(r) for r in command.PER_INTERVAL.split(",")] == list(study.DEFAULT_PER_INTERVAL)
    assert tuple(command.SAMPLERS.split(",")) == study.DEFAULT_SAMPLERS
    assert command.INTERVALS == study.DEFAULT_INTERVALS


def test_the_bootstrap_on_a_subset_of_columns_estimates_the_same_coverage():
    x = np.random.default_rng(4).exponential(size=(10, 30000))
    whole = interval_coverage(x, 1.0, rng=5)
    part = interval_coverage(x, 1.0, rng=5, bootstrap_columns=4000)
    assert part["t"] == whole["t"] and part["columns"] == 30000
    # 4000 of the same columns: within 3 binomial SEs of the coverage of all of them
    assert abs(part["bootstrap-t"] - whole["bootstrap-t"]) < 3 * math.sqrt(0.06 / 4000)
