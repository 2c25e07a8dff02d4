"""Each figure shows what its title claims: checked on the figure's own data (issue 17)."""

import numpy as np
import pytest


@pytest.fixture
def drawn(monkeypatch):
    """The matplotlib figures the drawing functions would save, kept instead."""
    import matplotlib.pyplot as plt

    import analysis.figures.lecture as lecture
    import analysis.figures.plots as plots

    kept = []
    monkeypatch.setattr(lecture, "save", lambda fig, path: kept.append(fig))
    monkeypatch.setattr(plots, "save", lambda fig, path: kept.append(fig))
    yield kept
    for fig in kept:
        plt.close(fig)


def test_pinhole_vs_lens_shows_the_blur(drawn):
    """At 48 x 32 the two panels differed by at most 0.046: the claim was invisible."""
    from analysis.figures.lecture import pinhole_vs_lens

    pinhole_vs_lens("unused.png", quick=True)
    pin, lens = (np.asarray(ax.images[0].get_array()) for ax in drawn[0].axes[:2])
    assert pin.shape[1] >= 240 and np.abs(pin - lens).max() > 0.1     # 0.18 here
    # the near rectangle stays sharp: somewhere both panels agree on a hard edge
    assert np.abs(np.diff(lens, axis=1)).max() > 0.5


def test_disk_map_cells_can_be_traced_from_square_to_disk(drawn):
    """20 colours over 64 cells repeated every 4 columns."""
    from analysis.figures.lecture import disk_maps

    disk_maps("unused.png", quick=True)
    for ax in drawn[0].axes:
        (cells,) = ax.collections
        assert len(cells.get_paths()) == 64, ax.get_title()
        colours = {tuple(np.round(c, 6)) for c in cells.get_facecolors()}
        assert len(colours) == 64, ax.get_title()


def test_spectra_have_a_colour_bar(drawn):
    from analysis.figures.lecture import spectra

    spectra("unused.png", quick=True)
    labels = [ax.get_ylabel() for ax in drawn[0].axes]
    assert "mean power (1: white noise)" in labels


def test_convergence_draws_the_reference_slopes(drawn):
    from analysis.convergence import convergence
    from analysis.figures.plots import convergence_figure

    result = convergence("disk", ["uniform", "jittered"], [16, 64, 256], 8, rng=0)
    convergence_figure(result, "unused.png")
    slopes = {}
    for line in drawn[0].axes[0].lines:
        if line.get_label().startswith("reference"):
            x, y = line.get_data()
            slopes[line.get_label()] = np.log(y[-1] / y[0]) / np.log(x[-1] / x[0])
    assert sorted(round(s, 6) for s in slopes.values()) == [-1.0, -0.75, -0.5]


def test_periodogram_axes_name_the_projected_dimensions(drawn, tmp_path):
    from analysis.cli import main

    assert main(["periodogram", "grid4d", "--n", "16", "--trials", "2", "--dims", "0,2",
                 "-o", str(tmp_path / "p.png")]) == 0
    pattern = drawn[0].axes[0]
    assert (pattern.get_xlabel(), pattern.get_ylabel()) == ("dimension 0", "dimension 2")


def test_motion_blur_compares_the_two_time_samplers_by_rmse(drawn):
    """Only one sampler's error was shown, with no RMSE."""
    from analysis.figures.lecture import motion_blur

    motion_blur("unused.png", quick=True)
    axes = [ax for ax in drawn[0].axes if ax.images]
    errors = [np.asarray(ax.images[0].get_array()) for ax in axes[1:3]]
    rmse = [float(np.sqrt(np.mean(e ** 2))) for e in errors]
    assert rmse[1] < rmse[0]                                 # stratified time wins
    assert f"{rmse[0]:.3f}" in axes[1].get_title() and f"{rmse[1]:.3f}" in axes[2].get_title()


def test_the_variance_figure_shows_what_its_title_says(drawn):
    """The title said variance concentrates on blurred edges; it sits on every edge,
    highest on the in-focus one, and the blur changes only the high-variance pixels."""
    from raytrace import reference
    from analysis.figures.lecture import variance

    variance("unused.png", quick=True)
    mean, var, blurred = (np.asarray(ax.images[0].get_array()) for ax in drawn[0].axes[:3:1]
                          if ax.images)
    assert "0 on flat regions" in drawn[0].get_suptitle()
    exact = reference("rect-defocus").image
    flat = np.zeros_like(exact, dtype=bool)
    flat[1:-1, 1:-1] = (np.abs(np.diff(exact, 2, axis=0))[:, 1:-1] < 1e-12) & \
        (np.abs(np.diff(exact, 2, axis=1))[1:-1] < 1e-12)
    assert np.all(var[flat] < 1e-12) and var[~flat].max() > 0
    changed = np.abs(blurred - mean) > 1e-12
    assert changed.any() and var[changed].min() >= np.quantile(var, 0.75) - 1e-15


def test_pareto_points_carry_their_samples_per_pixel(drawn):
    from analysis.figures.plots import pareto_figure
    from analysis.table import error_table

    result = error_table("checker-front", ["uniform", "jittered"], [1, 4], 2, seed=0, workers=1)
    pareto_figure(result, "unused.png")
    labels = sorted(t.get_text() for t in drawn[0].axes[0].texts)
    assert labels == ["1", "1", "4", "4"]


def test_pareto_draws_overhead_dominated_points_open_and_says_so(drawn):
    """At 48 x 32 compiled, 1 to 16 spp all took ~0.25 ms (16 spp 'faster' than 1): a
    point under twice its case's one-pixel render is drawn open, the title says its time
    is fixed cost, and names the engine (issue 36)."""
    from analysis.figures.plots import pareto_figure

    rows = [{"sampler": "uniform", "spp": spp, "rmse": 1 / spp, "seconds": seconds,
             "fixed_seconds": 1e-3} for spp, seconds in ((1, 1.1e-3), (16, 1.9e-3), (256, 5e-3))]
    result = {"scene": "checker-tilted", "arguments": {"trials": 4}, "rows": rows,
              "timing": {"engine": "numba"}}
    pareto_figure(result, "unused.png")
    ax = drawn[0].axes[0]
    faces = [line.get_markerfacecolor() for line in ax.lines if line.get_marker() == "o"
             and len(line.get_xdata()) == 1]
    assert faces[:2] == ["white", "white"] and faces[2] != "white"
    assert "engine numba" in ax.get_title() and "fixed cost" in ax.get_title()
    assert any("one-pixel render" in t.get_text() for t in ax.get_legend().get_texts())


def test_the_gallery_shows_the_strata_each_sampler_guarantees(drawn):
    import samplers
    from analysis.figures.lecture import gallery

    gallery("unused.png", quick=True)
    titles = [ax.get_title() for ax in drawn[0].axes]
    jittered = drawn[0].axes[titles.index("jittered")]        # the n = 16 panel
    from matplotlib.collections import LineCollection, PathCollection

    (scatter,) = [c for c in jittered.collections if isinstance(c, PathCollection)]
    points = scatter.get_offsets()
    a, b = samplers.balanced_factors(16, 2)
    cells = {(int(x * a), int(y * b)) for x, y in points}
    assert len(points) == 16 and len(cells) == 16              # one point per stratum
    (strata,) = [c for c in jittered.collections if isinstance(c, LineCollection)]
    segments = [tuple(map(tuple, s)) for s in strata.get_segments()]
    assert sorted(segments) == sorted([((i / a, 0), (i / a, 1)) for i in range(1, a)]
                                      + [((0, j / b), (1, j / b)) for j in range(1, b)])


def test_nrooks_identity_pairing_puts_samples_on_the_diagonal(drawn):
    from analysis.figures.lecture import nrooks_shuffle

    nrooks_shuffle("unused.png", quick=True)
    r = [np.corrcoef(*ax.collections[0].get_offsets().T)[0, 1] for ax in drawn[0].axes[:2]]
    assert r[0] > 0.95 and abs(r[1]) < 0.2


def test_the_correlation_artefact_leaves_structured_error(drawn):
    """Identity pairing's error is structured: neighbouring pixels' errors correlate."""
    from analysis.figures.lecture import correlation_artefact
    from analysis.metrics import lag1_autocorrelation

    correlation_artefact("unused.png", quick=True)
    axes = [ax for ax in drawn[0].axes if ax.images]
    identity, shuffled = (np.asarray(axes[i].images[0].get_array()) for i in (1, 3))
    assert lag1_autocorrelation(identity) > lag1_autocorrelation(shuffled) + 0.1


@pytest.mark.slow
def test_the_error_table_shows_nrooks_helping_axis_aligned_edges_more(drawn):
    from analysis.figures.lecture import error_table_figure

    error_table_figure("unused.png", quick=True)
    ax = drawn[0].axes[0]
    names = [t.get_text() for t in ax.get_xticklabels()]
    from matplotlib.container import BarContainer
    front, tilted = [c for c in ax.containers if isinstance(c, BarContainer)]
    i = names.index("nrooks")
    assert front.patches[i].get_height() < tilted.patches[i].get_height()
    j = names.index("jittered")
    assert front.patches[j].get_height() < 1 and tilted.patches[j].get_height() < 1


def test_adaptive_effort_goes_to_the_edges(drawn):
    from analysis.figures.lecture import adaptive

    adaptive("unused.png", quick=True)
    depth = np.asarray(drawn[0].axes[0].images[0].get_array())          # the render
    splits = np.asarray(drawn[0].axes[1].images[0].get_array())
    assert splits.max() > splits.min()                  # effort varies across the screen
    edges = np.zeros_like(depth, dtype=bool)
    edges[:, 1:] |= np.abs(np.diff(depth, axis=1)) > 0.05
    edges[1:, :] |= np.abs(np.diff(depth, axis=0)) > 0.05
    assert splits[edges].mean() > splits[~edges].mean()


@pytest.mark.slow
def test_figures_drawn_on_two_processes_are_the_bytes_drawn_on_one(tmp_path):
    """make_figures' workers draw whole figures; the figures do not depend on them."""
    from analysis.figures import make_figures

    only = ["disk-maps", "nrooks-shuffle", "motion-blur"]
    make_figures(tmp_path / "one", quick=True, only=only, progress=False, workers=1)
    make_figures(tmp_path / "two", quick=True, only=only, progress=False, workers=2)
    for name in only:
        assert (tmp_path / "one" / f"{name}.png").read_bytes() == \
            (tmp_path / "two" / f"{name}.png").read_bytes(), name
    assert sorted(p.name for p in (tmp_path / "two").iterdir()) == sorted(
        [f"{name}.png" for name in only] + ["index.md"])      # no scratch file left
