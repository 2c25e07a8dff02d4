"""Figures: periodogram panels and convergence charts."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.lines import Line2D

from ..error_spectrum import LOW_FREQUENCY
from ..spectrum import anisotropy, periodogram, radial_average
from ..timing import OVERHEAD_FACTOR, overhead_dominated
from .style import pyplot, save


def periodogram_figure(pattern, mean_p, title, path, dims=(0, 1), strata=None):
    """Pattern, mean periodogram (log colour, DC masked), radial average, anisotropy;
    ``dims`` names the two dimensions the pattern was projected on, ``strata`` (an
    `analysis.figures.strata.Strata`) is drawn under the pattern."""
    plt = pyplot()
    k_max = (mean_p.shape[0] - 1) // 2
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.6), layout="constrained")
    ax = axes[0]
    if strata is not None:
        strata.draw(ax, len(pattern))
        ax.grid(False)
    ax.scatter(pattern[:, 0], pattern[:, 1], s=max(1.0, 400 / len(pattern)), c="k", zorder=3)
    ax.set(xlim=(0, 1), ylim=(0, 1), aspect="equal", title="one pattern",
           xlabel=f"dimension {dims[0]}", ylabel=f"dimension {dims[1]}")
    masked = np.ma.masked_array(mean_p.T, mask=np.zeros_like(mean_p.T, bool))
    masked.mask[k_max, k_max] = True                       # DC term P(0) = N
    positive = mean_p[mean_p > 0]
    floor = positive.min() if positive.size else 1e-3
    img = axes[1].imshow(np.ma.maximum(masked, floor), origin="lower", norm=LogNorm(),
                         extent=(-k_max - 0.5, k_max + 0.5, -k_max - 0.5, k_max + 0.5))
    axes[1].set(title="mean periodogram (DC masked)", xlabel=f"$k$ along dimension {dims[0]}",
                ylabel=f"$k$ along dimension {dims[1]}")
    axes[1].grid(False)
    fig.colorbar(img, ax=axes[1], shrink=0.8, label="mean power (1: white noise)")
    r, power = radial_average(mean_p)
    axes[2].plot(r[1:], power[1:], "o-", ms=3)
    axes[2].axhline(1.0, color="grey", ls="--", label="white noise")
    axes[2].set(title="radial average", xlabel="|k|", ylabel="mean power")
    axes[2].legend()
    r, decibels = anisotropy(mean_p)
    axes[3].plot(r[1:], decibels[1:], "o-", ms=3)
    axes[3].set(title="anisotropy", xlabel="|k|", ylabel="dB")
    fig.suptitle(title)
    save(fig, path)


def convergence_figure(result, path):
    """RMSE against n on log-log axes, a line per sampler, slope and 95 % CI in the legend."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6), layout="constrained")
    for spec, curve in result["samplers"].items():
        lo, hi = curve["slope_ci"]
        ax.errorbar(curve["n"], curve["rmse"], yerr=curve["rmse_se"], marker="o", ms=4,
                    capsize=2, label=f"{spec}: slope {curve['slope']:.2f} [{lo:.2f}, {hi:.2f}]")
    # reference slopes through the first point of the uppermost curve
    first = max(result["samplers"].values(), key=lambda c: c["rmse"][0])
    n = np.array([min(c["n"][0] for c in result["samplers"].values()),
                  max(c["n"][-1] for c in result["samplers"].values())], dtype=float)
    for slope, style in ((-0.5, ":"), (-0.75, "--"), (-1.0, "-.")):
        ax.plot(n, first["rmse"][0] * (n / first["n"][0]) ** slope, style, color="0.55", lw=1,
                label=f"reference: n^{slope:g}")
    subject = result.get("integrand") or f"scene {result['scene']}"
    xlabel = "samples per pixel" if "scene" in result else "samples n"
    ax.set(xscale="log", yscale="log", xlabel=xlabel, ylabel="RMSE",
           title=f"{subject}: RMSE over {result['trials']} trials")
    ax.legend()
    save(fig, path)


def pareto_frontier(points):
    """Indices of the points no other point beats in both time and error (lower is better)."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    frontier, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            frontier.append(i)
            best = points[i][1]
    return frontier


def pareto_figure(result, path):
    """RMSE against seconds per render on log-log axes, a line per sampler, frontier marked.

    A point whose render takes under OVERHEAD_FACTOR times a one-pixel render of its case
    (`analysis.timing.overhead_dominated`) is drawn open: its time is mostly a render's
    fixed cost, which does not grow with the samples (at 48 x 32, 1 to 16 spp all take
    about 0.25 ms compiled), and the title says so: the order of such points in time is
    the timer's, not the samplers'.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8.5, 6), layout="constrained")
    rows = result["rows"]
    fixed = [overhead_dominated(r) for r in rows]
    _sampler_lines(ax, rows, fixed)
    points = [(r["seconds"], r["rmse"]) for r in rows]
    front = pareto_frontier(points)
    ax.plot([points[i][0] for i in front], [points[i][1] for i in front], "k--", lw=1.5,
            label="Pareto frontier", zorder=0)
    handles, _ = ax.get_legend_handles_labels()
    if any(fixed):
        handles.append(Line2D([], [], ls="", marker="o", mfc="white", mec="k",
                              label=f"open: under {OVERHEAD_FACTOR:g}x a one-pixel render"))
    timing = result.get("timing")
    engine = f", engine {timing['engine']}" if timing else ""
    title = (f"{result['scene']}: {result['arguments']['trials']} trials per point{engine}, "
             "labels: samples per pixel")
    if any(fixed):
        title += "\nopen points: time mostly a render's fixed cost, not its samples"
    ax.set(xscale="log", yscale="log", xlabel="seconds per render (steady state, median)",
           ylabel="RMSE", title=title)
    ax.legend(handles=handles, ncol=2)
    save(fig, path)


def _sampler_lines(ax, rows, fixed):
    """A line a sampler through its rows' (seconds, RMSE), each point labelled with its
    samples per pixel and drawn open where ``fixed`` (its time mostly fixed cost)."""
    for name in dict.fromkeys(r["sampler"] for r in rows):
        mine = [(r, f) for r, f in zip(rows, fixed) if r["sampler"] == name]
        line, = ax.plot([r["seconds"] for r, _ in mine], [r["rmse"] for r, _ in mine], "-",
                        label=name)
        color = line.get_color()
        for r, f in mine:
            ax.plot(r["seconds"], r["rmse"], "o", ms=5, color=color, mec=color,
                    mfc="white" if f else color)
            ax.annotate(f"{r['spp']:g}", (r["seconds"], r["rmse"]), textcoords="offset points",
                        xytext=(4, 3), fontsize=8, color=color)


def variance_figure(mean, variance, blurred, title, path):
    """Mean render, per-pixel variance and the adaptively blurred mean, side by side."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), layout="constrained")
    for ax, image, name in zip(axes, (mean, variance, blurred),
                               ("mean render", "variance across trials", "adaptive blur")):
        im = ax.imshow(image, cmap="gray" if name != "variance across trials" else "magma")
        ax.set(title=name, xticks=[], yticks=[])
        ax.grid(False)
        fig.colorbar(im, ax=ax, shrink=0.8)
    fig.suptitle(title)
    save(fig, path)


def audit_figure(replicates, report, path):
    """`samplab audit --figure`: one replicate in dimensions 0, 1; the projection with
    the largest star discrepancy; and that projection's mean periodogram."""
    plt = pyplot()
    n, dim = replicates.shape[1:]
    pairs = report["projections"]
    worst = max(pairs, key=lambda pair: pairs[pair]["star"]) if pairs else "0,1"
    i, j = (int(v) for v in worst.split(",")) if dim >= 2 else (0, 0)
    fig, axes = plt.subplots(1, 3, figsize=(15, 5), layout="constrained")
    size = max(1.0, 400 / n)
    for ax, (a, b), label in ((axes[0], (0, min(1, dim - 1)), "one replicate"),
                              (axes[1], (i, j), f"worst projection {i},{j}")):
        ax.scatter(replicates[0][:, a], replicates[0][:, b], s=size, c="k")
        star = pairs.get(f"{a},{b}", {}).get("star")
        ax.set(xlim=(0, 1), ylim=(0, 1), aspect="equal", xlabel=f"dimension {a}",
               ylabel=f"dimension {b}",
               title=label + ("" if star is None else f"\n(mean star discrepancy of {a},{b}: {star:.4f})"))
    k_max = max(8, int(np.sqrt(n)))
    mean_p = np.mean([periodogram(r, k_max, dims=(i, j)) for r in replicates], axis=0)
    masked = np.ma.masked_array(mean_p.T, mask=np.zeros_like(mean_p.T, bool))
    masked.mask[k_max, k_max] = True                       # DC term P(0) = N
    floor = mean_p[mean_p > 0].min() if np.any(mean_p > 0) else 1e-3
    img = axes[2].imshow(np.ma.maximum(masked, floor), origin="lower", norm=LogNorm(),
                         extent=(-k_max - 0.5, k_max + 0.5, -k_max - 0.5, k_max + 0.5))
    axes[2].set(title=f"mean periodogram of {i},{j} over {len(replicates)} replicates",
                xlabel=f"$k$ along dimension {i}", ylabel=f"$k$ along dimension {j}")
    axes[2].grid(False)
    fig.colorbar(img, ax=axes[2], shrink=0.8, label="mean power (1: white noise)")
    failed = [c["claim"] for c in report["claims"] if c["holds"] is False]
    fig.suptitle(f"audit of {report['sampler']}, n = {n}, {dim}D: "
                 + ("every claim holds" if not failed else "fails: " + ", ".join(failed)))
    save(fig, path)


def explain_figure(result, path, seed=0):
    """`samplab explain -o`: the integrand's power |f^|^2, each sampler's mean
    periodogram and their product per ring |k| (the variance each band carries), with
    the predicted and measured variances."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(16, 5), layout="constrained")
    r = np.arange(len(result["integrand_radial_energy"]))
    energy = np.asarray(result["integrand_radial_energy"])
    axes[0].semilogy(r[1:], energy[1:], "k-")
    axes[0].set(title=f"{result['integrand']}: power of f per ring", xlabel="|k|",
                ylabel="sum of |f^(k)|^2 over the ring")
    for name, v in result["samplers"].items():
        axes[1].plot(r[1:], np.asarray(v["radial_power"])[1:], label=name)
        axes[2].semilogy(r[1:], np.maximum(np.asarray(v["radial_contribution"])[1:], 1e-300),
                         label=f"{name}: predicted {v['predicted_variance']:.2e}, "
                               f"measured {v['measured_variance']:.2e}")
    axes[1].axhline(1.0, color="grey", ls="--", lw=1)
    axes[1].set(title=f"mean periodogram per ring ({result['trials']} patterns of {result['n']})",
                xlabel="|k|", ylabel="mean power (white noise 1)")
    axes[1].legend()
    axes[2].set(title="their product / n: the variance each ring carries", xlabel="|k|",
                ylabel="variance")
    axes[2].legend(fontsize=9)
    fig.suptitle(f"variance from spectra, {result['integrand']}, n = {result['n']}, seed {seed}")
    save(fig, path)


def error_spectrum_figure(result, path):
    """`samplab error-spectrum -o`: each sampler's radial error spectrum, normalised so
    that independent pixels are flat at 1, with the low-frequency band shaded."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 6.4), layout="constrained")
    for name, v in result["samplers"].items():
        ax.plot(v["radial"]["frequency"], v["radial"]["power"], "o-", ms=3,
                label=f"{name}: low-frequency power {v['low_frequency_power']:.2f} "
                f"± {v['low_frequency_power_se']:.2f}, RMSE {v['rmse']:.4f}")
    ax.axhline(1.0, color="grey", ls="--", lw=1, label="independent pixels")
    ax.axvspan(0, LOW_FREQUENCY, color="grey", alpha=0.12,
               label=f"low-frequency band (below {LOW_FREQUENCY:g} cycles per pixel): its mean "
               "is the low-frequency power")
    ax.set(xlabel="radial frequency (cycles per pixel; Nyquist 0.5)", ylabel="normalised error power",
           title=f"error spectrum, {result['scene']}, {result['spp']} spp\neach curve the mean "
           f"of {result['trials']} renders' spectra")
    # under the chart: inside, it covered the low frequencies, where the samplers differ
    fig.legend(loc="outside lower center", fontsize=9)
    save(fig, path)


def coverage_figure(result, path):
    """Coverage against R: a panel per method (Student-t, bootstrap-t) and per subject
    (integrand, scene), a line per sampler with its binomial SE as error bars (the
    controls dashed), the nominal 95 % as a grey line and, on the scene, each sampler's
    ceiling 1 - (pixel groups whose R replicates all agree and miss) dotted."""
    plt = pyplot()
    subjects = [key for key in ("integrand", "scene") if result[key] is not None]
    fig, axes = plt.subplots(len(subjects), 2, figsize=(11, 4.2 * len(subjects)),
                             layout="constrained", squeeze=False, sharey=True)
    per = result["per_interval"]
    for row, key in zip(axes, subjects):
        part = result[key]
        where = (f"{part['name']}, n = {part['n']}, {part['intervals']} intervals a point"
                 if key == "integrand" else
                 f"scene {part['name']}, {part['spp']} spp, {part['pixels']} pixels x "
                 f"{part['trials']} renders")
        for ax, method, label in zip(row, ("t", "bootstrap_t"), ("Student-t", "bootstrap-t")):
            handles, ceilings = [], []
            for spec, curve in part["curves"].items():
                dashed = spec in ("unscrambled", "shared-scramble")
                line = ax.errorbar(per, curve[method], yerr=curve[f"{method}_se"], marker="o",
                                   ms=3, capsize=2, ls="--" if dashed else "-")
                # the legend from the curve itself: an errorbar's entry drew the dashed
                # controls solid
                line[0].set_label(spec)
                handles.append(line[0])
                if key == "scene":
                    # no interval holds a value all R replicates missed: the ceiling
                    ceilings += ax.plot(per, [1 - m for m in curve["constant_missed"]], ":", lw=1,
                                        color=line[0].get_color(), label="1 - all-R-equal misses")
            handles += ceilings[:1]
            handles.append(ax.axhline(result["level"], color="0.3", lw=1,
                                      label=f"nominal {result['level']:.0%}"))
            ax.set(xscale="log", xlabel="replicates per interval R", ylim=(-0.02, 1.02))
            ax.set_title(f"{label} {result['level']:.0%}\n{where}", fontsize=10)
            ax.set_xticks(per, [str(r) for r in per])
            ax.minorticks_off()
        row[0].set_ylabel("coverage")
        # beside the panels, not over the curves (the controls run along 0)
        row[1].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1), fontsize=8)
    save(fig, path)
