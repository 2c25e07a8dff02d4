"""``samplab figures``: the lecture figures written to a folder, with an index that
names the command reproducing each (`make_figures`), drawn on several processes."""

from __future__ import annotations

import os
import shutil
import tempfile
from functools import partial

from samplers import check_int, info

from .._io import atomic_open
from .._pool import process_pool
from .._progress import progress_bar
from .lecture import FIGURES
from .style import FIGURE_FORMATS


def _counts(quick, small, full):
    return ",".join(map(str, small if quick else full))


# the standalone command that draws the same figure from the same numbers, where one
# exists (the figure's title may differ); the others are made only by `samplab figures`
COMMANDS = {
    "convergence": lambda quick, f: (
        "samplab convergence --integrand disk --samplers uniform,jittered,nrooks,sobol -n "
        f"{_counts(quick, [16, 64, 256, 1024], [16, 32, 64, 128, 256, 512, 1024, 2048, 4096])} "
        f"--trials {32 if quick else 256} --seed 0 -o convergence.{f}"),
    "pareto": lambda quick, f: (
        "samplab pareto --scene checker-front --samplers uniform,jittered,multijitter,sobol "
        f"--spp {_counts(quick, [1, 4, 16], [1, 4, 16, 64, 256])} --trials {4 if quick else 16} "
        f"--seed 0 -o pareto.{f}"),
    "variance": lambda quick, f: (
        f"samplab variance --scene rect-defocus --samplers jittered --spp 16 --trials "
        f"{8 if quick else 32} --seed 0 -o variance.{f}"),
    "explain": lambda quick, f: (
        "samplab explain --integrand disk --samplers uniform,jittered,sobol-owen -n 64 "
        f"--trials {128 if quick else 512} --seed 0 -o explain.{f}"),
}


def _command(name, out_dir, quick, format, gallery):
    if name in COMMANDS:
        return COMMANDS[name](quick, format)
    flags = " --quick" if quick else ""
    if format != "png":
        flags += f" --format {format}"
    if name == "gallery":
        flags += "".join(f" {k} {v}" for k, v in gallery.items() if v)
    return f"samplab figures -o {out_dir} --only {name}{flags}"


def _draw(job, workers):
    """Draw one figure: ``(name, path)``."""
    name, path, quick, gallery_options = job
    options = gallery_options if name == "gallery" else {}
    FIGURES[name][0](path, quick, workers=workers, **options)
    return name, path


def make_figures(out_dir, *, quick=False, only=None, progress=None, format="png", samplers=None,
                 counts=None, workers=None):
    """Write the chosen figures as ``out_dir/NAME.FORMAT`` (png, svg or pdf) and an index
    ``out_dir/index.md`` naming the command that reproduces each; ``samplers`` and
    ``counts`` choose the gallery's columns and point counts (default: every per-pixel
    sampler at 16 and 256 points). ``workers`` processes draw whole figures at once
    (default: one per core); the figures do not depend on it."""
    names = _check_figures(out_dir, only, format, samplers, counts)
    workers = min(os.cpu_count() or 1, len(names)) if workers is None else check_int(workers, "workers")
    if not os.path.isdir(out_dir):
        os.makedirs(out_dir)
    gallery_options = {"samplers_shown": samplers, "counts": tuple(counts or (16, 256))}
    paths = {name: os.path.join(out_dir, f"{name}.{format}") for name in names}
    bar = progress_bar(len(names), progress, label="samplab figures")
    try:
        if workers == 1:
            for name in names:
                _draw((name, paths[name], quick, gallery_options), None)
                bar.update()
        else:
            _draw_in_workers(names, paths, quick, gallery_options, workers, bar)
    finally:
        bar.close()
    _write_index(out_dir, names, quick, format, samplers, counts)
    return names


def _check_figures(out_dir, only, format, samplers, counts):
    """The figures' names, every argument checked before the folder is made."""
    if format not in FIGURE_FORMATS:
        raise ValueError(f"format must be one of {', '.join(FIGURE_FORMATS)}, got {format!r}")
    names = list(FIGURES) if only is None else list(only)
    for name in names:
        if name not in FIGURES:
            raise ValueError(f"unknown figure {name!r}; valid names: {', '.join(FIGURES)}")
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise ValueError(f"-o {out_dir!r} is a file; give a folder for the figures")
    for name in samplers or ():
        info(name)
    for count in counts or ():
        check_int(count, "counts")
    return names


def _draw_in_workers(names, paths, quick, gallery_options, workers, bar):
    """Whole figures on separate processes (mostly matplotlib time, which figures do not
    share), each figure's own work on one core. Workers draw into a scratch folder and
    this process writes the outputs, so an interrupted run (workers terminated
    mid-figure) leaves nothing half-written and names what it wrote."""
    with tempfile.TemporaryDirectory(prefix="samplab-figures-") as scratch:
        jobs = [(name, os.path.join(scratch, os.path.basename(paths[name])), quick,
                 gallery_options) for name in names]
        with process_pool(workers, len(jobs)) as pool:
            for name, drawn in pool.imap_unordered(partial(_draw, workers=1), jobs):
                with open(drawn, "rb") as source, atomic_open(paths[name], "wb") as target:
                    shutil.copyfileobj(source, target)
                bar.update()


def _write_index(out_dir, names, quick, format, samplers, counts):
    """out_dir/index.md: a row a figure with the command that reproduces it (an --only
    run keeps the other figures' rows)."""
    shown = {"--samplers": ",".join(samplers or ()), "--n": ",".join(map(str, counts or ()))}
    index = os.path.join(out_dir, "index.md")
    entries = _index_entries(index)
    entries.update({n: f"| ![{n}]({n}.{format}) | {FIGURES[n][1]} | "
                       f"`{_command(n, out_dir, quick, format, shown)}` |" for n in names})
    lines = ["# samplab lecture figures", "", "| figure | what it shows | command |", "|---|---|---|"]
    lines += [entries[n] for n in FIGURES if n in entries]
    with atomic_open(index) as handle:
        handle.write("\n".join(lines) + "\n")


def _index_entries(index):
    """{figure name: its row} of an existing index.md (empty if there is none)."""
    entries = {}
    if os.path.isfile(index):
        with open(index) as handle:
            lines = handle.read().splitlines()
        for line in lines:
            if line.startswith("| ![") and "](" in line:
                name = line[4:line.index("](")]
                if name in FIGURES:
                    entries[name] = line
    return entries
