"""The lecture figures: ``samplab figures -o DIR`` writes each as PNG plus an index."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.colors import LogNorm, hsv_to_rgb

import samplers
from raytrace import reference, render, render_samples
from raytrace.adaptive import four_corners, variance_adaptive
from raytrace.scene import variant as _scene
from samplers import concentric_map, polar_map

from ..convergence import convergence
from ..explain import explain
from ..spectrum import mean_periodogram, radial_average
from ..table import error_table
from ..variance import adaptive_blur, variance_map
from .plots import convergence_figure as draw, explain_figure, pareto_figure, variance_figure
from .strata import guaranteed_strata
from .style import ERROR_CMAP, pyplot, save

def gallery_samplers():
    """Every per-pixel sampler (the screen samplers need a screen), in registry order."""
    return [n for n in samplers.names() if not samplers.info(n).screen]


GALLERY_COLUMNS = 7


def gallery(path, quick, workers=None, samplers_shown=None, counts=(16, 256)):
    """One pattern per sampler at each of ``counts``, with the strata its claims
    guarantee (`analysis.figures.strata`)."""
    plt = pyplot()
    names = list(samplers_shown or gallery_samplers())
    columns = min(GALLERY_COLUMNS, len(names))
    blocks = -(-len(names) // columns)
    rows = blocks * len(counts)
    fig, axes = plt.subplots(rows, columns, figsize=(2.4 * columns, 2.5 * rows + 0.6),
                             layout="constrained", squeeze=False)
    for ax in axes.ravel():
        ax.set_visible(False)
    for index, name in enumerate(names):
        block, col = divmod(index, columns)
        for k, n in enumerate(counts):
            ax = axes[block * len(counts) + k, col]
            ax.set_visible(True)
            p = samplers.get(name)(n, samplers.info(name).default_dim, rng=index * 10 + k)
            strata = guaranteed_strata(name, n)
            strata.draw(ax, n)
            ax.scatter(p[:, 0], p[:, 1], s=14 if n <= 16 else 3, c="k", zorder=3)
            ax.set(xlim=(0, 1), ylim=(0, 1), aspect="equal", xticks=[], yticks=[])
            ax.grid(False)
            ax.set_title(name if k == 0 else "", fontsize=12)
            ax.set_xlabel(strata.claim or "no strata claimed", fontsize=8)
            if col == 0:
                ax.set_ylabel(f"n = {n}")
    fig.suptitle("Sampler gallery: one pattern each, with the strata its claims guarantee")
    save(fig, path)


def spectra(path, quick, workers=None):
    plt = pyplot()
    names = ["uniform", "jittered", "nrooks", "multijitter", "sobol"] + ([] if quick else ["poisson"])
    trials = 8 if quick else 64
    fig, axes = plt.subplots(2, len(names), figsize=(3.2 * len(names), 6.4), layout="constrained")
    for col, name in enumerate(names):
        p = mean_periodogram(name, 256, 8 if samplers.info(name).serial else trials, 32, rng=col)
        shown = p.copy()
        shown[32, 32] = np.nan
        image = axes[0, col].imshow(np.nan_to_num(shown.T, nan=1.0), origin="lower",
                                    norm=LogNorm(vmin=0.01, vmax=10),
                                    extent=(-32.5, 32.5, -32.5, 32.5))
        axes[0, col].set(title=name, xlabel="$k_x$")
        axes[0, col].grid(False)
        r, radial = radial_average(p)
        axes[1, col].plot(r[1:], radial[1:])
        axes[1, col].axhline(1.0, color="grey", ls="--", lw=1)
        axes[1, col].set(xlabel="|k|", ylim=(0, 2))
    axes[0, 0].set_ylabel("$k_y$")
    fig.colorbar(image, ax=axes[0, :], shrink=0.8, label="mean power (1: white noise)")
    axes[1, 0].set_ylabel("radial mean power")
    fig.suptitle(f"Mean periodograms of 256 points ({trials} patterns) and radial averages; "
                 "dashed: white noise")
    save(fig, path)


def nrooks_shuffle(path, quick, workers=None):
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 5), layout="constrained")
    scene = _scene("rect-defocus")
    columns = scene.camera.resolution[0]
    first = [(i % columns, i // columns) for i in range(40)]
    for ax, pairing in zip(axes, ("identity", "shuffled")):
        # the samples the renders trace, not another draw of their distribution
        p = render_samples(scene, "nrooks", 16, strategy=pairing, rng=1,
                           pixels=first).reshape(-1, 4)
        r = np.corrcoef(p[:, 0], p[:, 2])[0, 1]
        ax.scatter(p[:, 0], p[:, 2], s=4, c="k")
        ax.set(xlim=(0, 1), ylim=(0, 1), aspect="equal", xlabel="pixel x within the pixel",
               ylabel="lens u", title=f"{pairing} pairing: r = {r:.2f}")
    fig.suptitle("N-rooks pixel and lens samples of renders of rect-defocus (16 spp, their first "
                 "40 pixels):\npairing index k with k puts every sample on the diagonal")
    save(fig, path)


def disk_maps(path, quick, workers=None):
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.6), layout="constrained")
    k = 8
    t = np.linspace(0, 1, 60)
    # one colour per cell, traceable from square to disk: hue by column, lightness by row
    colours = [hsv_to_rgb((i / k, 0.85, 0.35 + 0.65 * j / (k - 1))) for i in range(k) for j in range(k)]
    for ax, (name, fn) in zip(axes, (("square", lambda u: u), ("polar", polar_map),
                                     ("concentric", concentric_map))):
        cells = []
        for i in range(k):
            for j in range(k):
                edge = np.concatenate([np.stack([i + t, j + 0 * t], 1), np.stack([i + 1 + 0 * t, j + t], 1),
                                       np.stack([i + 1 - t, j + 1 + 0 * t], 1), np.stack([i + 0 * t, j + 1 - t], 1)]) / k
                cells.append(fn(np.clip(edge, 0, 1 - 1e-12)))
        # one collection for the 64 cells: a fill per cell cost seconds in layout and drawing
        ax.add_collection(PolyCollection(cells, facecolors=colours, edgecolors="k", linewidths=0.3))
        ax.autoscale_view()
        ax.set(aspect="equal", title=name, xticks=[], yticks=[])
        ax.grid(False)
    fig.suptitle("An 8 x 8 grid of strata carried to the lens (hue: column, lightness: row): "
                 "polar makes thin wedges, concentric keeps cells compact (both preserve area)")
    save(fig, path)


def _images(path, panels, title, cmap="gray"):
    plt = pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 3.6), layout="constrained")
    # every error panel of a figure on one colour scale, so they compare by eye
    lim = max([float(np.abs(image).max()) for _, image, sym in panels if sym] + [1e-9])
    for ax, (name, image, symmetric) in zip(np.atleast_1d(axes), panels):
        if symmetric:
            im = ax.imshow(image, cmap=ERROR_CMAP, vmin=-lim, vmax=lim)
            fig.colorbar(im, ax=ax, shrink=0.8)
        else:
            ax.imshow(image, cmap=cmap, vmin=0, vmax=1)
        ax.set(title=name, xticks=[], yticks=[])
        ax.grid(False)
    fig.suptitle(title)
    save(fig, path)


def pinhole_vs_lens(path, quick, workers=None):
    size = [240, 160] if quick else [480, 320]   # at 48 x 32 the blur hides in the pixels
    pin = reference(_scene("rect-defocus", f_number=0.0, resolution=size)).image
    lens = reference(_scene("rect-defocus", resolution=size)).image
    _images(path, [("pinhole (R = 0)", pin, False), ("thin lens f/2, focus 1.2 m", lens, False)],
            "The rectangle world, exact references: only the near rectangle stays sharp")


def correlation_artefact(path, quick, workers=None):
    scene = _scene("rect-defocus")
    ref = reference(scene).image
    spp = 16 if quick else 64
    ident = render(scene, "jittered", spp, strategy="identity", rng=1, workers=workers)
    shuf = render(scene, "jittered", spp, strategy="shuffled", rng=1, workers=workers)
    _images(path, [("identity pairing", ident, False), ("error", ident - ref, True),
                   ("shuffled pairing", shuf, False), ("error", shuf - ref, True)],
            f"Jittered pixel and lens patterns, {spp} spp: paired in index order the defocus "
            "blur is sampled along one diagonal and the error is structured")


def motion_blur(path, quick, workers=None):
    scene = _scene("motion")
    ref = reference(scene).image
    uni = render(scene, "uniform", 4, rng=2, workers=workers)
    jit = render(scene, "jittered", 4, rng=2, workers=workers)
    rmse_uni, rmse_jit = (float(np.sqrt(np.mean((image - ref) ** 2))) for image in (uni, jit))
    _images(path, [("exact", ref, False),
                   (f"uniform time, 4 spp: error, RMSE {rmse_uni:.3f}", uni - ref, True),
                   (f"stratified time, 4 spp: error, RMSE {rmse_jit:.3f}", jit - ref, True)],
            f"Motion blur, a rectangle sliding during the shutter: stratifying time on its own "
            f"cuts the RMSE {rmse_uni / rmse_jit:.1f}x against uniform time")


def error_table_figure(path, quick, workers=None):
    plt = pyplot()
    trials = 4 if quick else 16
    names = ["uniform", "jittered", "nrooks", "nqueens", "multijitter", "cmj", "sobol", "halton"]
    fig, ax = plt.subplots(figsize=(10, 4.8), layout="constrained")
    width = 0.38
    for offset, scene in ((-width / 2, "checker-front"), (width / 2, "checker-tilted")):
        result = error_table(scene, names, [16], trials, seed=0, workers=workers)
        rows = {r["sampler"]: r for r in result["rows"]}
        base = rows["uniform"]["rmse"]
        ax.bar(np.arange(len(names)) + offset, [rows[n]["rmse"] / base for n in names], width,
               yerr=[rows[n]["rmse_se"] / base for n in names], label=scene, capsize=2)
    ax.set_xticks(np.arange(len(names)), names)
    ax.set(ylabel="RMSE / uniform RMSE", title=f"The error table at 16 spp ({trials} trials): "
           "N-rooks helps axis-aligned edges, much less diagonal ones")
    ax.legend()
    save(fig, path)


def convergence_figure(path, quick, workers=None):
    counts = [16, 64, 256, 1024] if quick else [16, 32, 64, 128, 256, 512, 1024, 2048, 4096]
    result = convergence("disk", ["uniform", "jittered", "nrooks", "sobol"], counts,
                         32 if quick else 256, rng=0)
    draw(result, path)


def pareto(path, quick, workers=None):
    result = error_table("checker-front", ["uniform", "jittered", "multijitter", "sobol"],
                         [1, 4, 16] if quick else [1, 4, 16, 64, 256], 4 if quick else 16, seed=0,
                         workers=workers)
    pareto_figure(result, path)


def variance(path, quick, workers=None):
    mean, var = variance_map("rect-defocus", "jittered", 16, 8 if quick else 32, rng=0,
                             workers=workers)
    variance_figure(mean, var, adaptive_blur(mean, var),
                    "rect-defocus, jittered 16 spp: the variance is 0 on flat regions and sits on "
                    "the edges; the adaptive blur changes only the high-variance pixels", path)


def adaptive(path, quick, workers=None):
    plt = pyplot()
    fc = four_corners("checker-front", 8)
    va = variance_adaptive("rect-defocus", 16, rng=0)
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.8), layout="constrained")
    axes[0].imshow(fc.image, cmap="gray", vmin=0, vmax=1)
    axes[0].set_title(f"four-corners, checker-front ({fc.rays / fc.image.size:.1f} rays/pixel)")
    im = axes[1].imshow(fc.per_pixel, cmap="viridis")
    axes[1].set_title("deepest split per pixel")
    fig.colorbar(im, ax=axes[1], shrink=0.8)
    im = axes[2].imshow(va.per_pixel, cmap="magma")
    axes[2].set_title("variance-adaptive rays per pixel, rect-defocus (budget 16)")
    fig.colorbar(im, ax=axes[2], shrink=0.8)
    for ax in axes:
        ax.set(xticks=[], yticks=[])
        ax.grid(False)
    fig.suptitle("Adaptive sampling: where the effort goes")
    save(fig, path)


def explain_spectra(path, quick, workers=None):
    result = explain("disk", ["uniform", "jittered", "sobol-owen"], 64,
                     trials=128 if quick else 512, rng=0)
    explain_figure(result, path, seed=0)


#: name: (function(path, quick, workers=None), what it shows); ``workers`` bounds the
#: processes or threads a figure's own work may use
FIGURES = {
    "gallery": (gallery, "one pattern per sampler at n = 16 and 256, strata drawn"),
    "spectra": (spectra, "mean periodograms and radial averages"),
    "nrooks-shuffle": (nrooks_shuffle, "N-rooks pixel/lens pairing, identity against shuffled"),
    "disk-maps": (disk_maps, "a stratified grid through the polar and concentric maps"),
    "pinhole-vs-lens": (pinhole_vs_lens, "pinhole against thin lens on the rectangle world"),
    "correlation-artefact": (correlation_artefact, "identity vs shuffled pairing, with errors"),
    "motion-blur": (motion_blur, "motion blur: uniform against stratified time, errors and RMSE"),
    "error-table": (error_table_figure, "the error table as a bar chart, both boards"),
    "convergence": (convergence_figure, "RMSE against n on the disk integrand, with slopes"),
    "pareto": (pareto, "RMSE against seconds per render, Pareto frontier"),
    "variance": (variance, "variance map and adaptive blur"),
    "adaptive": (adaptive, "four-corner subdivision depth and variance-adaptive sample counts"),
    "explain": (explain_spectra, "variance from spectra: the disk's power, the samplers' "
                "spectra and their product, predicted and measured variances"),
}
