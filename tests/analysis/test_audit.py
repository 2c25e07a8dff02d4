"""samplab audit: every built-in sampler audits clean against its own claims, and each
failure the issue lists, reproduced by a fixture sampler, is caught."""

import json

import numpy as np
import pytest

import samplers
from analysis.audit import audit_points, audit_sampler, net_t, progressive, xor_closed_fraction
from samplab_runner import samplab


@pytest.mark.slow
@pytest.mark.parametrize("name", samplers.names())
@pytest.mark.parametrize("n", [64, 48])
def test_every_built_in_sampler_audits_clean_against_its_claims(name, n):
    info = samplers.info(name)
    if not info.accepts(n):
        n = 49 if info.accepts(49) else 64
    report = audit_sampler(name, n, replicates=32 if name != "poisson" else 8, rng=1,
                           slopes=name not in ("poisson", "nqueens") and n == 64)
    failed = [c for c in report["claims"] if c["holds"] is False]
    assert not failed, failed


@pytest.mark.slow
def test_three_dimensional_samplers_have_even_projections():
    for name in ("uniform", "jittered", "nrooks", "sobol", "sobol-owen", "halton", "oa"):
        n = 49 if name == "oa" else 64
        report = audit_sampler(name, n, 4, rng=2, slopes=False)
        assert not [c for c in report["claims"] if c["holds"] is False], name
        assert len(report["projections"]) == 6


# --- fixtures: the bugs of the issue, each as a sampler ---------------------------------

def seed_ignored(n, dim=2, *, rng=None, batch=None):
    """QuantLib #2731: the seed is ignored, so replicates are identical."""
    return samplers.jittered(n, dim, rng=12345)


def correlated_dimensions(n, dim=3, *, rng=None, batch=None):
    """three-gpu-pathtracer #530 / pbrt-v4 #441: a padded dimension repeats another."""
    points = samplers.jittered(n, dim, rng=rng)
    if dim > 2:
        points[:, 2] = (points[:, 0] * 0.999 + 0.0005) % 1.0
    return points


def blocks_not_nets(n, dim=2, *, rng=None, batch=None):
    """Cycles 44daeaae: power-of-two prefixes are nets, the aligned blocks after the
    first half are not (the second half shuffled)."""
    gen = np.random.default_rng(rng)
    points = samplers.sobol_owen(n, dim, rng=gen)
    half = n // 2
    points[half:] = points[half:][gen.permutation(n - half)]
    return points


def test_a_sampler_that_ignores_its_seed_is_caught():
    report = audit_sampler(seed_ignored, 64, rng=0)
    assert report["replicates_independent"] is False and report["randomization"] == "none"
    assert report["replicate_details"]["identical"] is True


def test_correlated_replicates_are_caught():
    base = samplers.jittered(64, rng=0)
    drift = np.stack([(base + 0.0004 * r) % 1.0 for r in range(32)])
    report = audit_points(drift, claims={"replicates_independent": True})
    assert report["replicates_independent"] is False
    assert report["claims"][0]["holds"] is False


def test_a_padded_dimension_repeating_another_is_flagged():
    report = audit_sampler(correlated_dimensions, 64, 3, rng=0)
    flagged = [pair for pair, p in report["projections"].items() if p["flagged"]]
    assert flagged == ["0,2"]


def test_prefixes_without_blocks_are_caught():
    report = audit_points(np.stack([blocks_not_nets(64, rng=s) for s in range(8)]),
                          claims={"progressive": True})
    assert report["progressive"] == {"prefixes": True, "blocks": False}
    assert report["claims"][0]["holds"] is False


def claim_of(function, claims, n, slopes=True):
    """The audit of ``function`` registered with ``claims``: the first claim's verdict."""
    samplers.register("test-claimed", function, claims=claims)
    try:
        report = audit_sampler("test-claimed", n, rng=0, slopes=slopes)
    finally:
        samplers.unregister("test-claimed")
    return next(c for c in report["claims"] if c["claim"] == next(iter(claims)))


def test_an_affine_scramble_labelled_owen_fails_its_claim():
    """scipy #15398: a linear matrix scramble documented as Owen's."""
    claim = claim_of(samplers.sobol, {"randomization": "owen"}, 64)
    assert claim["measured"] == "affine" and claim["holds"] is False


def test_a_random_shift_is_a_rotation():
    base = samplers.sobol(64, rng=0)
    shifts = np.random.default_rng(0).random((8, 1, 2))
    assert audit_points((base[None] + shifts) % 1.0)["randomization"] == "rotation"


# --- the checks against independent counts ----------------------------------------------

def test_net_t_against_a_direct_count():
    """Hammersley's 2^m points (i / n, radical inverse) are a (0, m, 2)-net; a random
    set of 64 is not, and its t is the smallest level at which every elementary box
    holds 2^t points, counted here box by box."""
    m = 6
    i = np.arange(2**m)
    radical = np.array([int(format(k, f"0{m}b")[::-1], 2) for k in i])
    assert net_t(i, radical, m) == 0
    gen = np.random.default_rng(4)
    x, y = gen.integers(0, 2**m, 2**m), gen.integers(0, 2**m, 2**m)
    t = net_t(x, y, m)

    def is_net(t):
        for a in range(m - t + 1):
            b = m - t - a
            for cx in range(2**a):
                for cy in range(2**b):
                    inside = np.sum((x >> (m - a) == cx) & (y >> (m - b) == cy))
                    if inside != 2**t:
                        return False
        return True
    assert is_net(t) and (t == 0 or not is_net(t - 1))


def test_xor_closure_separates_affine_from_owen():
    assert xor_closed_fraction(samplers.sobol(64, rng=3)) == 1.0
    assert xor_closed_fraction(samplers.sobol_owen(64, rng=3)) < 0.05


def test_progressive_on_a_single_net_and_on_uniform():
    assert progressive(samplers.pmj02(64, rng=0)) == {"prefixes": True, "blocks": True}
    assert progressive(samplers.uniform(64, rng=0))["prefixes"] is False


@pytest.mark.slow
def test_cli_audits_a_sampler_a_module_function_and_point_files(tmp_path):
    def run(*args):
        return samplab("audit", *args)
    out = run("pmj02", "--n", "32", "--format", "json")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["t_value"] == {"0,1": 0} and all(c["holds"] is not False for c in report["claims"])
    module = tmp_path / "mine.py"
    module.write_text("import numpy as np\n"
                      "def fixed(n, dim=2, *, rng=None, batch=None):\n"
                      "    return np.random.default_rng(0).random((n, dim))\n")
    out = run(f"{module}:fixed", "--n", "16", "--format", "json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["replicates_independent"] is False
    files = []
    for k in range(4):
        path = tmp_path / f"r{k}.npy"
        np.save(path, samplers.sobol_owen(16, rng=k))
        files.append(str(path))
    out = run(*files)
    assert out.returncode == 0 and "4 replicates of 16 points" in out.stdout
    for bad, message in [(("nosuch",), "unknown sampler"), ((str(module) + ":nothing",), "no function"),
                         (("sobol", "--trials", "1"), "--trials must be >= 2"),
                         (("oa", "--n", "12"), "square of a prime power")]:
        out = run(*bad)
        assert out.returncode == 2 and message in out.stderr and len(out.stderr.strip().splitlines()) == 1


def test_white_noise_claiming_stratified_convergence_fails():
    claim = claim_of(samplers.uniform, {"rmse_class": "stratified"}, 16)
    assert claim["holds"] is False and -0.65 < claim["measured"]["disk"] < -0.35


@pytest.mark.slow
def test_the_figure_shows_the_worst_projection(tmp_path):
    """--figure draws the projection with the largest star discrepancy: the padded
    dimension that repeats dimension 0 (its points on a line)."""
    import matplotlib.image

    module = tmp_path / "padded.py"
    module.write_text("import numpy as np, samplers\n"
                      "def padded(n, dim=3, *, rng=None, batch=None):\n"
                      "    p = samplers.jittered(n, dim, rng=rng)\n"
                      "    if dim > 2:\n"
                      "        p[:, 2] = p[:, 0]\n"
                      "    return p\n")
    figure = tmp_path / "audit.png"
    out = samplab("audit", f"{module}:padded", "--n", "64", "--dim", "3", "--no-slopes",
                  "--format", "json", "--figure", figure)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    worst = max(report["projections"], key=lambda pair: report["projections"][pair]["star"])
    assert worst == "0,2" and report["projections"]["0,2"]["flagged"]
    assert report["slopes"] is None
    assert matplotlib.image.imread(figure).shape[2] in (3, 4)


def test_padded_nets_are_read_pair_by_pair():
    """Two 2D nets padded together (4D) are a net in neither 4D nor the cross pairs:
    the scramble is still told apart in each net pair (Mitsuba's ldsampler is such a
    sampler: XOR-shifted (0, 2)-sequences, one per pair of dimensions)."""
    for name, expected in (("sobol-owen", "owen"), ("sobol", "affine")):
        padded = samplers.stratified_groups(64, (2, 2), sampler=name, rng=5, batch=16)
        report = audit_points(padded)
        assert report["t_value"]["0,1"] == 0 and report["t_value"]["2,3"] == 0
        assert report["t_value"]["0,2"] > 0
        assert report["randomization"] == expected, name


def test_a_declared_grid_is_counted_cell_by_cell():
    from analysis.audit import declared_grid

    points = samplers.jittered(12, 2, rng=3)                 # 4 x 3 cells
    assert declared_grid(points, "balanced") == {"cells": [4, 3], "one_per_cell": True, "max_count": 1}
    crowded = points.copy()
    crowded[0] = crowded[1]
    card = declared_grid(crowded, "balanced")
    assert card["one_per_cell"] is False and card["max_count"] == 2
    assert claim_of(samplers.uniform, {"grid": "balanced"}, 16, slopes=False)["holds"] is False


# --- issue 28: the independence check's blind spots, each as a fixture ------------------

def reordered_set(n, dim=2, *, rng=None, batch=None):
    """One point set, reordered per replicate: the arrays differ, the set does not."""
    points = samplers.sobol_owen(n, dim, rng=7)
    return points[np.random.default_rng(rng).permutation(n)]


def shared_scramble(n, dim=2, *, rng=None, batch=None):
    """Dimension 0's scramble shared by every replicate, dimension 1's drawn."""
    fixed = samplers.sobol_owen(n, dim, rng=7)
    drawn = samplers.sobol_owen(n, dim, rng=rng)
    return np.stack([fixed[:, 0], drawn[:, 1]], axis=1)


def test_one_point_set_reordered_per_replicate_is_not_independent():
    report = audit_sampler(reordered_set, 64, rng=0, slopes=False)
    assert report["replicates_independent"] is False
    assert report["replicate_details"]["identical"] is True


def test_a_scramble_shared_in_one_dimension_is_caught():
    report = audit_sampler(shared_scramble, 64, rng=0, slopes=False)
    assert report["replicates_independent"] is False
    assert report["replicate_details"]["shared_dimensions"] == [0]


@pytest.mark.parametrize("count", [12, 16])
def test_correlated_replicates_are_caught_with_few_replicates(count):
    """With R <= 16 the old limit 4 / sqrt(R) was >= 1 and could not fail; the
    permutation test catches a drift of 0.004 a replicate from R = 12 on."""
    base = samplers.jittered(64, rng=0)
    drift = np.stack([(base + 0.004 * r) % 1.0 for r in range(count)])
    report = audit_points(drift)
    assert report["replicates_independent"] is False, report["replicate_details"]
    assert report["replicate_details"]["lag1_p"] <= 1e-3


def test_too_few_replicates_for_the_lag1_test_say_so():
    for count in (2, 3, 6):
        report = audit_points(samplers.jittered(64, rng=1, batch=count),
                              claims={"replicates_independent": True})
        assert report["replicates_independent"] is None
        assert report["claims"][0]["holds"] is None
    # the set checks still fail what they see at any R
    twice = np.stack([samplers.jittered(64, rng=1)] * 2)
    assert audit_points(twice)["replicates_independent"] is False


@pytest.mark.slow
@pytest.mark.parametrize("count", [7, 8, 16, 32, 64])
def test_the_lag1_tests_false_alarm_rate_is_its_alpha(count):
    """Independent uniform replicates, 400 audits of each R: the permutation test flags
    about ALPHA = 1e-3 of them (at most 3 of 400: P(Binomial(400, 1e-3) > 3) < 1e-3)."""
    from analysis.audit._replicates import ALPHA, replicate_independence

    gen = np.random.default_rng(count)
    flagged = sum(replicate_independence(gen.random((count, 32, 2)), rng=k)[0] is False
                  for k in range(400))
    assert ALPHA == 1e-3 and flagged <= 3, flagged


def test_a_point_at_one_gets_no_t_value():
    points = samplers.sobol_owen(64, rng=0, batch=4)
    points[0, 5, 0] = 1.0
    report = audit_points(points, claims={"t_value": 0, "in_unit_cube": True})
    assert report["in_unit_cube"] is False and report["t_value"] is None
    verdicts = {c["claim"]: c["holds"] for c in report["claims"]}
    assert verdicts == {"t_value": None, "in_unit_cube": False}
