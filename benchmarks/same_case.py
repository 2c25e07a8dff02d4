"""One case, every place that times it: checker-tilted, uniform, 16 spp.

`make demo` (`samplab demo`), the tutorial's table, `samplab table`, `samplab pareto`,
the explorer's row (`compute_side`, after the kernels `serve` loads) and notebook 04's
table each time a render of this case. Each runs in a fresh process, as a user would
start it, and prints its ms a render and the engine it names (``-`` where the output
names none).

Measured 2026-12-24 (AMD EPYC, 2 cores shared with other jobs, load ~3), ms a render:
before each table named one engine (each table let 'auto' pick from its total rays): demo
0.28, tutorial 7.67, table 13.92, pareto 0.28, explorer 0.28, notebook 0.29; after (one
engine a table, named, steady-state medians): 0.28-0.30, 0.28, 0.28-0.38, 0.29-0.36,
0.28, 0.27, every one on numba.

Run:
    python benchmarks/same_case.py            # every path (about a minute on 2 cores)
    python benchmarks/same_case.py table explorer
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile

import _path  # noqa: F401

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SAMPLAB = os.path.join(os.path.dirname(sys.executable), "samplab")
SCENE, SAMPLER, SPP = "checker-tilted", "uniform", 16


def _markdown_ms(text):
    """(ms a render, engine) of the uniform 16-spp row of the first markdown table in
    ``text`` whose header names SCENE."""
    block = text[text.index(f"Scene {SCENE}"):]
    header = next(line for line in block.splitlines() if line.startswith("| sampler"))
    column = [c.strip() for c in header.split("|")].index("ms/render")
    row = next(line for line in block.splitlines() if line.startswith(f"| {SAMPLER} | {SPP} |"))
    engine = re.search(r"engine (\w+)", block.splitlines()[0])
    return float(row.split("|")[column]), engine.group(1) if engine else "-"


def _python(code):
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                         check=True)
    return out.stdout


def demo():
    out = subprocess.run([SAMPLAB, "demo"], capture_output=True, text=True, check=True)
    return _markdown_ms(out.stdout)


def tutorial():
    text = open(os.path.join(ROOT, "docs", "tutorial.md")).read()
    code = text.split("## 3.")[1].split("```python")[1].split("```")[0]
    return _markdown_ms(_python(code))


def _row_of(rows, spp=SPP):
    row = next(r for r in rows if r["sampler"] == SAMPLER and int(r["spp"]) == spp)
    return float(row["seconds"]) * 1e3, row.get("engine") or "-"


def table():
    out = subprocess.run([SAMPLAB, "table", "--scene", SCENE, "--samplers", SAMPLER, "--spp",
                          str(SPP), "--format", "json"], capture_output=True, text=True, check=True)
    return _row_of(json.loads(out.stdout)["rows"])


def pareto():
    import csv

    with tempfile.TemporaryDirectory() as folder:
        data = os.path.join(folder, "p.csv")
        subprocess.run([SAMPLAB, "pareto", "--scene", SCENE, "--samplers",
                        "uniform,jittered,multijitter,sobol", "--spp", "1,4,16,64,256",
                        "--trials", "16", "-o", os.path.join(folder, "p.png"), "--data", data],
                       capture_output=True, text=True, check=True)
        rows = list(csv.DictReader(open(data)))
    ladder = ", ".join(f"{s}: {_row_of(rows, s)[0]:.2f}" for s in (1, 4, 16, 64, 256))
    ms, engine = _row_of(rows)
    return ms, f"{engine}  (uniform ms by spp {ladder})"


def explorer():
    code = ("import raytrace\nfrom analysis.explore import compute_side, scene_at\n"
            "raytrace.prefer_compiled(1 << 23)\n"       # what `samplab explore` does first
            f"side = compute_side(raytrace.load_scene({SCENE!r}), {SAMPLER!r}, {SPP}, "
            "'shuffled', 0, 8)\n"
            f"wide = compute_side(scene_at({SCENE!r}, 64), {SAMPLER!r}, {SPP}, 'shuffled', 0, 8)\n"
            "print(side.row['seconds'] * 1e3, side.row.get('engine', '-'), "
            "wide.row['seconds'] * 1e3)\n")
    ms, engine, wide = _python(code).split()
    return float(ms), f"{engine}  (page default 64 x 43: {float(wide):.2f} ms)"


def notebook():
    """Notebook 04's table cell, on SCENE instead of its checker-front."""
    book = json.load(open(os.path.join(ROOT, "notebooks", "04-speed-vs-accuracy.ipynb")))
    cell = next("".join(c["source"]) for c in book["cells"]
                if "error_table(" in "".join(c["source"]))
    code = ("import matplotlib\nmatplotlib.use('Agg')\nimport matplotlib.pyplot as plt\n"
            "QUICK = False\n" + cell.replace('"checker-front"', repr(SCENE)).replace(
                "'checker-front'", repr(SCENE))
            + "\nimport json\nprint(json.dumps([{k: r.get(k) for k in ('sampler', 'spp', "
            "'seconds', 'engine')} for r in result['rows']]))\n")
    return _row_of(json.loads(_python(code).splitlines()[-1]))


PATHS = {"demo": demo, "tutorial": tutorial, "table": table, "pareto": pareto,
         "explorer": explorer, "notebook": notebook}


def main(names):
    print(f"{SCENE}, {SAMPLER}, {SPP} spp: ms a render as each place reports it")
    for name in names or PATHS:
        ms, engine = PATHS[name]()
        print(f"{name:>9}: {ms:7.2f} ms  engine {engine}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
