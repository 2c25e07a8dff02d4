"""samplab against Mitsuba 3 on the same two scenes, like for like: rays/s and true errors.

Both programs render benchmarks/peer_scenes/*.toml (Mitsuba through
benchmarks/mitsuba_adapter.py) at 256 x 256, in this one process.

Speed: each cell pairs a samplab sampler with Mitsuba's sampler of the same method
(uniform / independent, jittered / stratified, multijitter / multijitter, oa joint /
orthogonal) at the sample count Mitsuba really uses (it rounds 16 to 25 and 256 to
289 for orthogonal, and samplab renders the same count). After one warm-up render
of each, the two programs alternate render for render (which goes first alternates
too); the ratio is Mitsuba's best time over samplab's best (> 1: samplab faster),
with the range of the per-round ratios as its spread.

Error: every render of both programs is scored against samplab's reference of the
scene (RMSE, mean over trials with its standard error; bias; largest pixel error),
every sampler of each program at 16, 25, 256 and 289 spp; each program's best at a
count is taken only among renders that used exactly that count.

Run it with Mitsuba through `make bench-peers` (its own .venv-peers), or here without
Mitsuba for samplab's rows only:
    python benchmarks/peers.py [--out build/peers] [--quick] [--no-mitsuba]
Writes DIR/peers.md, DIR/peers.json and DIR/peers.png (RMSE against seconds).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time

import _path  # noqa: F401  (must precede the samplers import)
from _path import load_local

SCENES = ("checker-horizon", "rect-lens")
SCENE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "peer_scenes")
# (samplab sampler, strategy, Mitsuba sampler): the same method in both programs
PAIRS = (("uniform", "shuffled", "independent"), ("jittered", "shuffled", "stratified"),
         ("multijitter", "shuffled", "multijitter"), ("oa", "joint", "orthogonal"))
SPEED_SPPS = (16, 256)
# each program's fastest CPU option: samplab's compiled kernels (which 'auto' would skip
# below 2^21 rays in a process that has not loaded them yet), Mitsuba's LLVM variant
ENGINE = "numba"
ERROR_SPPS = (16, 25, 256, 289)
# samplab's samplers in the error table: 'shuffled' pairs pixel and lens patterns at
# random, 'joint' draws the 4D pattern at once
SAMPLAB_SAMPLERS = (("uniform", "shuffled"), ("jittered", "shuffled"), ("multijitter", "shuffled"),
                    ("pmj02", "shuffled"), ("sobol-owen", "shuffled"), ("sobol-owen", "joint"),
                    ("oa", "shuffled"), ("oa", "joint"))


def cpu_name():
    """The CPU's model name (from /proc/cpuinfo) and whether it has AVX-512."""
    try:
        with open("/proc/cpuinfo") as handle:
            text = handle.read()
    except OSError:
        return platform.processor() or platform.machine()
    model = next((line.split(":", 1)[1].strip() for line in text.splitlines()
                  if line.startswith("model name")), platform.machine())
    return model + (", AVX-512" if " avx512f" in text else "")


def load_peer_scene(name, resolution=None):
    from raytrace.scene import load_scene, scene_from_dict
    import tomllib

    path = os.path.join(SCENE_DIR, f"{name}.toml")
    if resolution is None:
        return load_scene(path)
    with open(path, "rb") as handle:
        data = tomllib.load(handle)
    data["camera"]["resolution"] = list(resolution)
    return scene_from_dict(data, path)


def score(images, reference):
    """RMSE (mean of per-render RMSEs, with SE), bias and max |error| of renders."""
    import numpy as np

    errors = np.asarray(images, dtype=np.float64) - reference
    rmse = np.sqrt(np.mean(errors**2, axis=(1, 2)))
    se = float(rmse.std(ddof=1) / math.sqrt(len(rmse))) if len(rmse) > 1 else math.nan
    return {"rmse": float(rmse.mean()), "rmse_se": se, "bias": float(errors.mean()),
            "max_error": float(np.abs(errors).max())}


def _timed_trials(render_once, trials):
    """Warm-up render, then ``trials`` timed ones: (images, best seconds, first seconds)."""
    start = time.perf_counter()
    render_once(10_000)
    first = time.perf_counter() - start
    images, best = [], math.inf
    for trial in range(trials):
        start = time.perf_counter()
        images.append(render_once(trial))
        best = min(best, time.perf_counter() - start)
    return images, best, first


def _label(sampler, strategy):
    return sampler if strategy == "shuffled" else f"{sampler} ({strategy})"


def samplab_rows(scene, reference, spps, trials, samplers=SAMPLAB_SAMPLERS):
    """Every samplab sampler at every count it takes: time and error."""
    import samplers as registry
    from raytrace import render

    rows = []
    pixels = scene.camera.resolution[0] * scene.camera.resolution[1]
    for spp in spps:
        for sampler, strategy in samplers:
            if not registry.info(sampler).accepts(spp):
                continue
            images, seconds, _ = _timed_trials(
                lambda seed: render(scene, sampler, spp, strategy=strategy, rng=seed, engine=ENGINE), trials)
            rows.append({"program": "samplab", "variant": ENGINE,
                         "sampler": _label(sampler, strategy), "spp_asked": spp, "spp_used": spp,
                         "seconds": seconds, "rays_per_s": pixels * spp / seconds,
                         **score(images, reference)})
    return rows


def _mitsuba_renderer(scene, sampler, spp):
    """(render(seed) -> luminance image, the sample count Mitsuba uses)."""
    import mitsuba as mi
    import numpy as np

    peer = load_local("mitsuba_adapter").load(scene, sampler, spp)
    used = int(peer.sensors()[0].sampler().sample_count())

    def render_once(seed):
        image = mi.render(peer, spp=used, seed=seed)
        return np.array(image, dtype=np.float64)[..., 0]   # luminance (or R = G = B)
    return render_once, used


def mitsuba_rows(scene, reference, spps, trials, samplers, variant):
    import mitsuba as mi

    mi.set_variant(variant)
    rows = []
    pixels = scene.camera.resolution[0] * scene.camera.resolution[1]
    for spp in spps:
        for sampler in samplers:
            render_once, used = _mitsuba_renderer(scene, sampler, spp)
            images, seconds, first = _timed_trials(render_once, trials)
            rows.append({"program": "mitsuba", "variant": variant, "sampler": sampler,
                         "spp_asked": spp, "spp_used": used, "seconds": seconds,
                         "first_render_s": first, "rays_per_s": pixels * used / seconds,
                         **score(images, reference)})
    return rows


def speed_cells(scene, reference, spps, rounds, pairs=PAIRS):
    """Like-for-like timing: per pair and count, both programs alternate renders."""
    import mitsuba as mi

    from raytrace import render

    mi.set_variant("llvm_ad_mono")
    pixels = scene.camera.resolution[0] * scene.camera.resolution[1]
    cells = []
    for spp in spps:
        for ours, strategy, theirs in pairs:
            theirs_once, used = _mitsuba_renderer(scene, theirs, spp)

            def ours_once(seed, ours=ours, strategy=strategy, used=used):
                return render(scene, ours, used, strategy=strategy, rng=seed, engine=ENGINE)
            ours_once(10_000), theirs_once(10_000)          # warm-up: compile, JIT, caches
            times = {"samplab": [], "mitsuba": []}
            images = {"samplab": [], "mitsuba": []}
            for r in range(rounds):
                order = (("samplab", ours_once), ("mitsuba", theirs_once))
                for program, once in (order if r % 2 == 0 else order[::-1]):
                    start = time.perf_counter()
                    images[program].append(once(r))
                    times[program].append(time.perf_counter() - start)
            ratios = [m / s for s, m in zip(times["samplab"], times["mitsuba"])]
            best_s, best_m = min(times["samplab"]), min(times["mitsuba"])
            cells.append({"pair": f"{_label(ours, strategy)} / {theirs}", "spp_asked": spp,
                          "spp_used": used, "samplab_s": best_s, "mitsuba_s": best_m,
                          "samplab_mrays": pixels * used / best_s / 1e6,
                          "mitsuba_mrays": pixels * used / best_m / 1e6,
                          "ratio": best_m / best_s, "ratio_min": min(ratios), "ratio_max": max(ratios),
                          "samplab_rmse": score(images["samplab"], reference)["rmse"],
                          "mitsuba_rmse": score(images["mitsuba"], reference)["rmse"]})
            print(f"  {cells[-1]['pair']} {used} spp: ratio {cells[-1]['ratio']:.2f}",
                  file=sys.stderr, flush=True)
    return cells


def best_rows(rows, spps):
    """Each program's lowest-RMSE row at each count, among rows that used that count."""
    best = {}
    for spp in spps:
        for program in ("samplab", "mitsuba"):
            exact = [r for r in rows if r["program"] == program and r["spp_used"] == spp
                     and r["variant"] != "scalar_rgb"]
            if exact:
                best[(spp, program)] = min(exact, key=lambda r: r["rmse"])
    return best


def mitsuba_sample_counts(scene, asked=(10, 32, 100, 1000)):
    """What each Mitsuba sampler makes of a requested sample count (it rounds silently)."""
    import mitsuba as mi

    adapter = load_local("mitsuba_adapter")
    mi.set_variant("llvm_ad_mono")
    return {sampler: {str(n): int(adapter.load(scene, sampler, n).sensors()[0].sampler().sample_count())
                      for n in asked}
            for sampler in adapter.MITSUBA_SAMPLERS}


def mitsuba_reference_row(scene, reference, spp):
    """Mitsuba's own "converged" render (independent sampler) against samplab's reference."""
    import mitsuba as mi
    import numpy as np

    adapter = load_local("mitsuba_adapter")
    mi.set_variant("llvm_ad_mono")
    start = time.perf_counter()
    image = np.array(mi.render(adapter.load(scene, "independent", spp), spp=spp, seed=7),
                     dtype=np.float64)[..., 0]
    seconds = time.perf_counter() - start
    return {"spp": spp, "seconds": seconds, **score([image], reference)}


def startup_seconds(with_mitsuba, repeats=3):
    """Wall time of a whole 64 x 64, 16-spp render from a fresh process, per scene:
    `samplab render` from the command line, and the same through Mitsuba's Python API
    (import, load, render, to numpy)."""
    import subprocess
    import tempfile

    out = {}
    for name in SCENES:
        path = os.path.join(SCENE_DIR, f"{name}.toml")
        with tempfile.TemporaryDirectory() as tmp:
            command = [sys.executable, "-m", "analysis.cli", "render", "--scene", path,
                       "--resolution", "64x64", "--spp", "16", "-o", os.path.join(tmp, "out.npy")]
            entry = {"samplab": _best_wall(command, repeats)}
        if with_mitsuba:
            script = (
                "import sys; sys.path[:0] = [%r]\n"
                "import _path, dataclasses, numpy as np, mitsuba as mi\n"
                "mi.set_variant('llvm_ad_mono')\n"
                "from raytrace import load_scene\n"
                "s = load_scene(%r)\n"
                "s = dataclasses.replace(s, camera=dataclasses.replace(s.camera, resolution=(64, 64)))\n"
                "np.array(mi.render(_path.load_local('mitsuba_adapter').load(s, 'independent', 16)))\n"
            ) % (os.path.dirname(os.path.abspath(__file__)), path)
            entry["mitsuba"] = _best_wall([sys.executable, "-c", script], repeats)
        out[name] = entry
    return out


def _best_wall(command, repeats):
    import subprocess

    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        best = min(best, time.perf_counter() - start)
    return best


def markdown(result):
    lines = [f"# samplab against Mitsuba 3 ({result['machine']})", ""]
    if result.get("startup"):
        lines += ["Whole 64 x 64, 16-spp render from a fresh process (best of 3, seconds):", "",
                  "| scene | `samplab render` | Mitsuba (import + load + render) |", "|---|---|---|"]
        for name, entry in result["startup"].items():
            peer = f"{entry['mitsuba']:.2f}" if "mitsuba" in entry else "-"
            lines.append(f"| {name} | {entry['samplab']:.2f} | {peer} |")
        lines.append("")
    if result.get("mitsuba_sample_counts"):
        counts = result["mitsuba_sample_counts"]
        asked = list(next(iter(counts.values())))
        lines += ["Sample counts Mitsuba really uses (asked in the header):", "",
                  "| sampler | " + " | ".join(asked) + " |", "|---|" + "---|" * len(asked)]
        lines += [f"| {name} | " + " | ".join(str(c[a]) for a in asked) + " |" for name, c in counts.items()]
        lines.append("")
    for scene in result["scenes"]:
        ref = scene["reference"]
        lines += [f"## {scene['name']} ({scene['resolution'][0]} x {scene['resolution'][1]})", "",
                  f"samplab reference: {ref['method']}, exact={ref['exact']}, largest bound "
                  f"{ref['max_bound']:.2g}, RMS standard error {ref.get('rms_se', 0.0):.2g}, "
                  f"{ref['seconds']:.1f} s.", ""]
        if scene.get("speed"):
            rounds = scene["speed_rounds"]
            lines += [f"Like for like, {rounds} alternating rounds after a warm-up of each; ratio = "
                      "Mitsuba's best time / samplab's best time (> 1: samplab faster), in "
                      "brackets the range of the per-round ratios:", "",
                      "| samplab / Mitsuba sampler | spp (asked/used) | samplab s | Mitsuba s "
                      "| samplab M rays/s | Mitsuba M rays/s | ratio [range] | RMSE samplab | RMSE Mitsuba |",
                      "|---|---|---|---|---|---|---|---|---|"]
            for c in scene["speed"]:
                lines.append(f"| {c['pair']} | {c['spp_asked']}/{c['spp_used']} | {c['samplab_s']:.4f} | "
                             f"{c['mitsuba_s']:.4f} | {c['samplab_mrays']:.1f} | {c['mitsuba_mrays']:.1f} | "
                             f"{c['ratio']:.2f} [{c['ratio_min']:.2f}, {c['ratio_max']:.2f}] | "
                             f"{c['samplab_rmse']:.5f} | {c['mitsuba_rmse']:.5f} |")
            lines.append("")
        best = best_rows(scene["rows"], ERROR_SPPS)
        if best:
            lines += ["Lowest RMSE of each program's samplers at a sample count (renders that used "
                      "exactly that count):", "", "| spp | samplab best | Mitsuba best |", "|---|---|---|"]
            for spp in ERROR_SPPS:
                cells = []
                for program in ("samplab", "mitsuba"):
                    r = best.get((spp, program))
                    cells.append("-" if r is None else
                                 f"{r['rmse']:.5f} ± {r['rmse_se']:.5f} ({r['sampler']})")
                if cells != ["-", "-"]:
                    lines.append(f"| {spp} | {cells[0]} | {cells[1]} |")
            lines.append("")
        lines += ["Every render (best time of the trials after a warm-up):", "",
                  "| program | variant | sampler | spp (asked/used) | s per render | M rays/s "
                  "| RMSE | bias | max error | first render s |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for r in scene["rows"]:
            first = f"{r['first_render_s']:.2f}" if "first_render_s" in r else "-"
            lines.append(f"| {r['program']} | {r['variant']} | {r['sampler']} | {r['spp_asked']}/"
                         f"{r['spp_used']} | {r['seconds']:.3f} | {r['rays_per_s'] / 1e6:.1f} | "
                         f"{r['rmse']:.5f} ± {r['rmse_se']:.5f} | {r['bias']:+.5f} | "
                         f"{r['max_error']:.3f} | {first} |")
        if scene.get("mitsuba_reference"):
            m = scene["mitsuba_reference"]
            lines += ["", f"Mitsuba's own {m['spp']}-spp reference against samplab's: RMSE "
                      f"{m['rmse']:.5f}, bias {m['bias']:+.6f}, max error {m['max_error']:.4f} "
                      f"({m['seconds']:.1f} s)."]
        lines.append("")
    return "\n".join(lines)


def chart(result, path):
    """RMSE against seconds per render, both programs' samplers, one panel per scene."""
    from analysis.figures.style import pyplot, save

    plt = pyplot()
    fig, axes = plt.subplots(1, len(result["scenes"]), figsize=(7 * len(result["scenes"]), 6.2),
                             layout="constrained", squeeze=False)
    for ax, scene in zip(axes[0], result["scenes"]):
        ax.set_prop_cycle(color=plt.cm.tab20.colors)     # more series than the default 10
        series = {}
        for r in scene["rows"]:
            series.setdefault((r["program"], r["variant"], r["sampler"]), []).append(r)
        for (program, variant, sampler), rows in series.items():
            rows = sorted(rows, key=lambda r: r["seconds"])
            style = "o-" if program == "samplab" else "s--"
            label = f"{program} {sampler}" + (f" ({variant})" if variant == "scalar_rgb" else "")
            ax.plot([r["seconds"] for r in rows], [r["rmse"] for r in rows], style, ms=5, label=label)
        ax.set(xscale="log", yscale="log", xlabel="seconds per render (256 x 256)",
               ylabel="RMSE against samplab's reference",
               title=f"{scene['name']}: a line per sampler, "
                     f"{', '.join(str(n) for n in sorted({r['spp_asked'] for r in scene['rows']}))} spp asked")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=9)
    save(fig, path)


def run(out, quick=False, with_mitsuba=True, resolution=None, trials=None, rounds=None):
    import numpy as np

    from raytrace import reference as samplab_reference

    trials = trials or (2 if quick else 3)
    rounds = rounds or (3 if quick else 7)
    error_spps = (16, 25) if quick else ERROR_SPPS
    speed_spps = (16,) if quick else SPEED_SPPS
    result = {"machine": f"{cpu_name()}, {os.cpu_count()} cores, Python "
                         f"{platform.python_version()}, numpy {np.__version__}", "scenes": []}
    for name in SCENES:
        scene = load_peer_scene(name, resolution)
        print(f"{name}: reference ...", file=sys.stderr, flush=True)
        start = time.perf_counter()
        ref = samplab_reference(scene, estimate_spp=256 if quick else 4096)
        entry = {"name": name, "resolution": list(scene.camera.resolution),
                 "reference": {"method": ref.method, "exact": ref.exact, "max_bound": ref.max_bound,
                               # an estimate's bound is 4 standard errors: its own RMS noise
                               "rms_se": float(np.sqrt(np.mean((ref.bound / 4.0) ** 2))),
                               "seconds": time.perf_counter() - start}, "rows": []}
        if with_mitsuba:
            print(f"{name}: like-for-like speed ...", file=sys.stderr, flush=True)
            entry["speed"] = speed_cells(scene, ref.image, speed_spps, rounds)
            entry["speed_rounds"] = rounds
        print(f"{name}: samplab errors ...", file=sys.stderr, flush=True)
        entry["rows"] += samplab_rows(scene, ref.image, error_spps, trials)
        if with_mitsuba:
            print(f"{name}: mitsuba errors ...", file=sys.stderr, flush=True)
            adapter = load_local("mitsuba_adapter")
            entry["rows"] += mitsuba_rows(scene, ref.image, error_spps, trials,
                                          adapter.MITSUBA_SAMPLERS, "llvm_ad_mono")
            entry["rows"] += mitsuba_rows(scene, ref.image, error_spps[:1], min(trials, 2),
                                          ("independent",), "scalar_rgb")
            entry["mitsuba_reference"] = mitsuba_reference_row(scene, ref.image, 256 if quick else 4096)
            if name == SCENES[0]:
                result["mitsuba_sample_counts"] = mitsuba_sample_counts(scene)
        result["scenes"].append(entry)
    if resolution is None:
        print("startup ...", file=sys.stderr, flush=True)
        result["startup"] = startup_seconds(with_mitsuba)
    os.makedirs(out, exist_ok=True)
    text = markdown(result)
    with open(os.path.join(out, "peers.md"), "w") as handle:
        handle.write(text)
    with open(os.path.join(out, "peers.json"), "w") as handle:
        handle.write(json.dumps(result, indent=1))
    chart(result, os.path.join(out, "peers.png"))
    print(text)
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="build/peers")
    parser.add_argument("--quick", action="store_true", help="fewer counts, trials and rounds")
    parser.add_argument("--no-mitsuba", action="store_true", help="samplab's rows only")
    args = parser.parse_args(argv)
    with_mitsuba = not args.no_mitsuba
    if with_mitsuba:
        try:
            import mitsuba  # noqa: F401
        except ImportError:
            print("peers: mitsuba is not installed here; run `make bench-peers` "
                  "(or pass --no-mitsuba)", file=sys.stderr)
            return 2
    run(args.out, quick=args.quick, with_mitsuba=with_mitsuba)
    return 0


if __name__ == "__main__":
    sys.exit(main())
