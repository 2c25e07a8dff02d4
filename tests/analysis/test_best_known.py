"""How far a set is from the best known star discrepancy (issue 28, part 2).

Oracles: the published optima (Clement, Doerr, Klamroth, Paquete 2023, four decimals);
the closed form of n = 1; two near-optimal sets published with 19 digits by a third
party (OpenEvolve's star-discrepancy runs, arXiv 2510.03650); the authors' own 2025 sets
of 20, 30 and 50 points with the discrepancy their solver reports (tests/data); a
brute-force star discrepancy over every critical box, written here.
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import samplers
from analysis.best_known import (BEST_KNOWN_STAR_2D, best_known_star, optimal_star_set,
                                 star_ratio)
from analysis.discrepancy import star_discrepancy_2d
from samplab_runner import samplab as _samplab

ROUNDING = 0.5e-4          # the table's four decimals


def brute_star(points):
    """sup over anchored boxes, from every corner built of coordinates and 1: the box
    [0, a) x [0, b) (too few points) and [0, a] x [0, b] (too many)."""
    p = np.asarray(points, dtype=float)
    xs = sorted(set(p[:, 0]) | {1.0})
    ys = sorted(set(p[:, 1]) | {1.0})
    worst = 0.0
    for a, b in itertools.product(xs, ys):
        opened = np.sum((p[:, 0] < a) & (p[:, 1] < b)) / len(p)
        closed = np.sum((p[:, 0] <= a) & (p[:, 1] <= b)) / len(p)
        worst = max(worst, a * b - opened, closed - a * b)
    return worst


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_the_optimiser_reaches_the_published_optimum(n):
    points, star = optimal_star_set(n, rng=n)
    assert abs(star - BEST_KNOWN_STAR_2D[n]) <= ROUNDING, (n, star)
    assert star == pytest.approx(brute_star(points), abs=1e-12)
    assert points.shape == (n, 2) and np.all((0 <= points) & (points < 1))


def test_one_point_is_the_golden_section():
    points, star = optimal_star_set(1, rng=0)
    golden = (math.sqrt(5) - 1) / 2
    assert star == pytest.approx(golden, abs=1e-8)
    np.testing.assert_allclose(points[0], [golden, golden], atol=1e-6)


@pytest.mark.parametrize("points, value", [
    ([[3.660254037844385411e-01, 3.660254037844384856e-01],
      [7.494427560044265579e-01, 8.660253779810006547e-01]], 0.3660),
    ([[2.000000000000000111e-01, 2.846174987854082628e-01],
      [6.180339887498947915e-01, 6.180339887498947915e-01],
      [9.008715921809610228e-01, 8.513073882714411456e-01]], 0.2847),
])
def test_published_near_optimal_sets_reproduce_their_values(points, value):
    assert abs(star_discrepancy_2d(points) - value) <= ROUNDING
    assert star_discrepancy_2d(points) == pytest.approx(brute_star(points), abs=1e-14)


def test_the_optimiser_and_the_third_party_set_agree_beyond_the_tables_digits():
    # two independent searches for n = 3 land on the same optimum to 1e-10
    third_party = star_discrepancy_2d([[0.2, 0.2846174987854082628],
                                       [0.6180339887498947915, 0.6180339887498947915],
                                       [0.9008715921809610228, 0.8513073882714411456]])
    assert optimal_star_set(3, rng=1)[1] == pytest.approx(third_party, abs=1e-10)


@pytest.mark.parametrize("n", ["20", "30", "50"])
def test_the_authors_published_sets_reproduce_their_discrepancy(n):
    data = json.loads((Path(__file__).parents[1] / "data" / "cdkp2025_sets.json").read_text())
    published = data["sets"][n]
    points = np.array(published["points"])
    assert len(points) == int(n)
    star = star_discrepancy_2d(points)
    assert star == pytest.approx(brute_star(points), abs=1e-14)
    # the solver's objective is the discrepancy to its feasibility tolerance (1e-6)
    assert published["z"] <= star <= published["z"] + 2e-6
    if int(n) > 20:
        assert published["z"] == BEST_KNOWN_STAR_2D[int(n)]
    else:                                      # not the optimum of 20 points
        assert star > BEST_KNOWN_STAR_2D[20]


@settings(max_examples=60, deadline=None)
@given(n=st.sampled_from(sorted(BEST_KNOWN_STAR_2D)), seed=st.integers(0, 2**32 - 1),
       sampler=st.sampled_from(["uniform", "jittered", "sobol-owen", "nrooks", "lattice",
                                "kronecker", "halton"]))
def test_no_set_beats_a_tabulated_optimum(n, seed, sampler):
    points = samplers.get(sampler)(n, 2, rng=seed)
    assert star_discrepancy_2d(points) >= BEST_KNOWN_STAR_2D[n] - ROUNDING


def test_the_table_decreases_and_stays_above_the_trivial_bound():
    sizes = sorted(BEST_KNOWN_STAR_2D)
    values = [BEST_KNOWN_STAR_2D[n] for n in sizes]
    assert all(a > b for a, b in zip(values, values[1:]))
    # a box just short of a point's far corner misses it: D* >= 1/(2n) in any dimension
    assert all(v >= 1 / (2 * n) for n, v in zip(sizes, values))


def test_lookup_and_ratio():
    assert best_known_star(21) is None and best_known_star(64) is None
    assert best_known_star(16)["value"] == 0.0739 and best_known_star(16)["optimal"]
    assert not best_known_star(100)["optimal"] and "PNAS" in best_known_star(100)["source"]
    r = star_ratio(samplers.get("sobol-owen")(16, 2, rng=0))
    assert r["ratio"] == pytest.approx(r["star"] / 0.0739) and r["ratio"] > 1
    assert star_ratio(np.random.default_rng(0).random((31, 2)))["ratio"] is None
    with pytest.raises(ValueError, match=r"points must be \(n, 2\)"):
        star_ratio(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="n must be at most 5"):
        optimal_star_set(6)


@pytest.mark.slow
def test_audit_and_analyse_print_the_ratio(tmp_path):
    out = _samplab("audit", "jittered", "-n", "16", "--no-slopes")
    assert out.returncode == 0, out.stderr
    assert "star discrepancy against the best known for n = 16" in out.stdout
    assert "x 0.0739 (optimal" in out.stdout
    path = tmp_path / "p.csv"
    assert _samplab("samples", "sobol-owen", "-n", "8", "-o", str(path)).returncode == 0
    out = _samplab("analyse", str(path))
    assert out.returncode == 0, out.stderr
    assert "| star_best_known | 0.1328 |" in out.stdout and "| star_ratio |" in out.stdout
