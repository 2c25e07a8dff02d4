"""How to compose a generic numba loop with a per-sampler compiled pattern.

The redesign wants each sampler to own a compiled per-pixel pattern function (it writes
a pixel's sample points from counter-based random words) in its own module, and the
renderer one generic loop that knows no sampler. This script builds, in a temporary
folder, a tiny package like that (`toy.words`: the jit options of samplers.kernels and a
splitmix64 counter hash of (key, pixel, index); `toy.engine`: the generic loop, a
checkerboard and the factory; `toy.uniform` and `toy.grid`: a uniform pattern and a
jittered 8 x 8 grid, each with its compositions) and measures these compositions, each
with both samplers:

- argument: `engine.loop(pattern, ...)` called from Python with the pattern's
  dispatcher as an argument (numba specialises the loop on the dispatcher's type);
- first-class: `engine.loop` behind an eagerly typed entry whose first argument is a
  first-class function type (`types.FunctionType`), given an eagerly typed pattern:
  one compiled loop for every pattern, the pattern called through a pointer;
- factory: `engine.make_loop(pattern)`, a jitted loop closing over the pattern;
- entry: `render_<sampler>` in the sampler's module, jitted with cache=True, whose
  own signature holds no function, calling `engine.loop(pattern_<sampler>, ...)`;
- entry, loop inline: the same entry calling `engine.loop_inline`, the same loop
  jitted with inline="always" (numba inlines it into the entry in its own IR, so the
  pattern is no longer a value passed to a compiled function: such a value is a
  pointer to the dispatcher object, a "dynamic global" numba refuses to cache);
- entry, both inline: the same, with the pattern jitted with inline="always" too;
- inlined: the baseline, the same loop with the pattern's code written inside it.

The toy work: 100,000 pixels (400 x 250) x 64 samples; per sample two uniforms from
the hash, mapped to the point by the pattern, a checkerboard evaluated at the point,
and a per-pixel mean written out (the means must agree across compositions).

Every cell (composition, sampler) has its own numba cache folder in the temporary
folder (NUMBA_CACHE_DIR), shared by its processes:
- cold: a fresh process on the empty cache, its wall time (Python and numba start-up,
  import, compile and the first call);
- warm: two more fresh processes, the best wall time, and the files each of them added
  to the cache (a composition that recompiles in every process writes new entries:
  the disk cache only grows);
- ns/sample: in one more process (its own cache; an untimed first call of every cell
  compiles it), every cell called once a round, the cells alternating within each round (the order reversed every other
  round), 7 rounds after a warm-up; the best and the range, and the best over the
  inlined baseline's best.
Last, a staleness check: the engine's source is edited (a constant the loop adds) and
a fresh process runs each composition on its warm cache: numba checks only the
cached function's own source file, so a kernel that loads from the cache after the
engine it compiled in changed returns the old result (STALE). The last column is
numba's warning, in the cold process, when it refused to cache a kernel.

Run (about two minutes on 2 cores; --rounds and --warm make it shorter):
    .venv/bin/python benchmarks/composition.py [--rounds 7] [--warm 2] [--keep]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time

import _path  # noqa: F401  (keeps benchmarks/ off sys.path)
from _path import load_local

WIDTH, HEIGHT, SPP = 400, 250, 64
SAMPLERS = ("uniform", "grid")
COMPOSITIONS = ("argument", "first-class", "factory", "entry", "entry, loop inline",
                "entry, both inline", "inlined")

WORDS = '''\
"""The jit options of samplers.kernels and a counter hash (splitmix64's finaliser)."""
import numba
import numpy as np

M1, M2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)
GOLDEN = np.uint64(0x9E3779B97F4A7C15)
S11, S27, S30, S31 = np.uint64(11), np.uint64(27), np.uint64(30), np.uint64(31)
TO_UNIT = 1.0 / 9007199254740992.0


def jit(function=None, *, signature=None, **options):
    options = dict(cache=True, nogil=True, fastmath=False, error_model="numpy", **options)
    wrap = numba.njit(**options) if signature is None else numba.njit(signature, **options)
    return wrap if function is None else wrap(function)


@jit
def mix(z):
    z = (z ^ (z >> S30)) * M1
    z = (z ^ (z >> S27)) * M2
    return z ^ (z >> S31)


@jit
def word(key, pixel, index):
    """A random 64-bit word of (key, pixel, index): two rounds of the mix."""
    return mix(mix(key ^ (np.uint64(pixel) * GOLDEN)) + np.uint64(index))


@jit
def unit(w):
    return np.float64(w >> S11) * TO_UNIT
'''

ENGINE = '''\
"""The generic loop: it knows no sampler, only a pattern's signature."""
import numpy as np
from numba import types

from .words import jit

BIAS = 0.0  # added to every mean (the staleness check edits it)
SCALE = 0.37
PATTERN_SIG = types.void(types.uint64, types.int64, types.float64[:, ::1])


@jit
def checker(x, y):
    return np.float64((np.int64(np.floor(x * SCALE)) + np.int64(np.floor(y * SCALE))) & 1)


def _loop(pattern, key, width, spp, out):
    points = np.empty((spp, 2))
    for pixel in range(out.shape[0]):
        pattern(key, pixel, points)
        x0, y0 = np.float64(pixel % width), np.float64(pixel // width)
        acc = 0.0
        for s in range(spp):
            acc += checker(x0 + points[s, 0], y0 + points[s, 1])
        out[pixel] = acc / spp + BIAS


loop = jit(_loop)
# the same loop inlined into its caller by numba (in its IR, before LLVM): the pattern
# is then a global of the caller, not a value passed to a compiled function
loop_inline = jit(inline="always")(_loop)


def _loop_first_class(pattern, key, width, spp, out):
    loop(pattern, key, width, spp, out)


_FIRST_CLASS = []


def first_class_loop():
    """The loop compiled once for any pattern of PATTERN_SIG (called through a pointer)."""
    if not _FIRST_CLASS:
        sig = types.void(types.FunctionType(PATTERN_SIG), types.uint64, types.int64,
                         types.int64, types.float64[::1])
        _FIRST_CLASS.append(jit(signature=sig)(_loop_first_class))
    return _FIRST_CLASS[0]


def typed(function):
    """A pattern compiled eagerly for PATTERN_SIG, to pass as a first-class function."""
    return jit(signature=PATTERN_SIG)(function)


def make_loop(pattern):
    @jit
    def closed(key, width, spp, out):
        points = np.empty((spp, 2))
        for pixel in range(out.shape[0]):
            pattern(key, pixel, points)
            x0, y0 = np.float64(pixel % width), np.float64(pixel // width)
            acc = 0.0
            for s in range(spp):
                acc += checker(x0 + points[s, 0], y0 + points[s, 1])
            out[pixel] = acc / spp + BIAS
    return closed
'''

SAMPLER = '''\
"""Sampler {name}: its pattern and its compositions with the engine's loop."""
import numpy as np

from . import engine
from .words import jit, unit, word


def _pattern_{name}(key, pixel, points):
    spp = points.shape[0]
    {setup}
    for s in range(spp):
{body8}


pattern_{name} = jit(_pattern_{name})
pattern_{name}_inline = jit(inline="always")(_pattern_{name})


def _pattern_{name}_typed(key, pixel, points):
    pattern_{name}(key, pixel, points)


def typed_pattern():
    return engine.typed(_pattern_{name}_typed)


render_{name}_factory = engine.make_loop(pattern_{name})


@jit
def render_{name}(key, width, spp, out):
    engine.loop(pattern_{name}, key, width, spp, out)


@jit
def render_{name}_loop_inline(key, width, spp, out):
    engine.loop_inline(pattern_{name}, key, width, spp, out)


@jit
def render_{name}_both_inline(key, width, spp, out):
    engine.loop_inline(pattern_{name}_inline, key, width, spp, out)


@jit
def render_{name}_inlined(key, width, spp, out):
    points = np.empty((spp, 2))
    for pixel in range(out.shape[0]):
        {setup}
        for s in range(spp):
{body12}
        x0, y0 = np.float64(pixel % width), np.float64(pixel // width)
        acc = 0.0
        for s in range(spp):
            acc += engine.checker(x0 + points[s, 0], y0 + points[s, 1])
        out[pixel] = acc / spp + engine.BIAS
'''

PATTERNS = {
    "uniform": ("pass", """\
points[s, 0] = unit(word(key, pixel, 2 * s))
points[s, 1] = unit(word(key, pixel, 2 * s + 1))"""),
    "grid": ("side = np.int64(np.sqrt(spp)); inv = 1.0 / side", """\
points[s, 0] = (s % side + unit(word(key, pixel, 2 * s))) * inv
points[s, 1] = (s // side + unit(word(key, pixel, 2 * s + 1))) * inv"""),
}

CHILD = '''\
import json, sys, time
start = time.perf_counter()
import numba  # noqa: E402
import numpy as np  # noqa: E402
after_numba = time.perf_counter()
WIDTH, HEIGHT, SPP = {width}, {height}, {spp}
KEY = np.uint64(0x5A17AB)


def runner(composition, sampler):
    import importlib
    from toy import engine
    module = importlib.import_module("toy." + sampler)
    out = np.empty(WIDTH * HEIGHT)
    if composition == "argument":
        pattern = getattr(module, "pattern_" + sampler)
        call = lambda: engine.loop(pattern, KEY, WIDTH, SPP, out)
    elif composition == "first-class":
        loop, pattern = engine.first_class_loop(), module.typed_pattern()
        call = lambda: loop(pattern, KEY, WIDTH, SPP, out)
    elif composition == "factory":
        kernel = getattr(module, "render_%s_factory" % sampler)
        call = lambda: kernel(KEY, WIDTH, SPP, out)
    elif composition == "entry":
        kernel = getattr(module, "render_" + sampler)
        call = lambda: kernel(KEY, WIDTH, SPP, out)
    elif composition == "entry, loop inline":
        kernel = getattr(module, "render_%s_loop_inline" % sampler)
        call = lambda: kernel(KEY, WIDTH, SPP, out)
    elif composition == "entry, both inline":
        kernel = getattr(module, "render_%s_both_inline" % sampler)
        call = lambda: kernel(KEY, WIDTH, SPP, out)
    else:
        kernel = getattr(module, "render_%s_inlined" % sampler)
        call = lambda: kernel(KEY, WIDTH, SPP, out)
    return call, out


mode = sys.argv[1]
if mode == "first":
    call, out = runner(sys.argv[2], sys.argv[3])
    call()
    end = time.perf_counter()
    print(json.dumps({{"numba": after_numba - start, "first": end - after_numba,
                      "mean": float(out.mean())}}))
else:
    cells = json.loads(sys.argv[2])
    rounds = int(sys.argv[3])
    runs = [runner(c, s) for c, s in cells]
    for call, _ in runs:  # compile (or load) and warm up
        call()
    times = [[] for _ in cells]
    for r in range(rounds):
        order = list(range(len(cells)))
        for i in (order if r % 2 == 0 else order[::-1]):
            t = time.perf_counter()
            runs[i][0]()
            times[i].append(time.perf_counter() - t)
    print(json.dumps({{"times": times, "means": [float(out.mean()) for _, out in runs]}}))
'''


def build(root):
    """Write the toy package and the child script under ``root``."""
    package = os.path.join(root, "pkg", "toy")
    os.makedirs(package)
    files = {"__init__.py": "", "words.py": WORDS, "engine.py": ENGINE}
    for name, (setup, body) in PATTERNS.items():
        files[f"{name}.py"] = SAMPLER.format(name=name, setup=setup,
                                             body8=textwrap.indent(body, " " * 8),
                                             body12=textwrap.indent(body, " " * 12))
    for name, text in files.items():
        with open(os.path.join(package, name), "w") as handle:
            handle.write(text)
    with open(os.path.join(root, "child.py"), "w") as handle:
        handle.write(CHILD.format(width=WIDTH, height=HEIGHT, spp=SPP))


def cache_files(folder):
    """(file count, bytes) of a numba cache folder."""
    count = size = 0
    for here, _, names in os.walk(folder):
        for name in names:
            count += 1
            size += os.path.getsize(os.path.join(here, name))
    return count, size


def child(root, cache, *args):
    """Run the child script in a fresh process; (its JSON, wall seconds)."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=os.path.join(root, "pkg"),
               PYTHONDONTWRITEBYTECODE="1")
    start = time.perf_counter()
    done = subprocess.run([sys.executable, os.path.join(root, "child.py"), *args], env=env,
                          capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    if done.returncode:
        raise RuntimeError(f"child {args} failed:\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1]), wall, done.stderr


def cache_warning(stderr):
    """numba's reason for not caching a function, shortened ('' if none)."""
    found = re.search(r'Cannot cache compiled function "(\w+)" as it uses ([\w ]+)', stderr)
    return f"{found.group(1)}: {found.group(2)}" if found else ""


def numba_version():
    done = subprocess.run([sys.executable, "-c", "import numba; print(numba.__version__)"],
                          capture_output=True, text=True, check=True)
    return done.stdout.strip()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7, help="steady-state rounds (7)")
    parser.add_argument("--warm", type=int, default=2, help="warm processes a cell (2)")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = parser.parse_args()
    started = time.perf_counter()
    cpu = load_local("peers").cpu_name()
    print("# composition of a generic numba loop with a per-sampler pattern")
    print(f"# {cpu}, {os.cpu_count()} cores, numba {numba_version()}, Python "
          f"{sys.version.split()[0]}; {WIDTH * HEIGHT:,} pixels x {SPP} samples")
    root = tempfile.mkdtemp(prefix="samplab-composition-")
    try:
        build(root)
        cells = [(c, s) for s in SAMPLERS for c in COMPOSITIONS]
        cache = {cell: os.path.join(root, "cache", re.sub(r"\W+", "_", "-".join(cell)))
                 for cell in cells}
        cold, warm, added, means, why = {}, {c: [] for c in cells}, {c: [] for c in cells}, {}, {}
        starts = []
        # ABAB across cells: every cell's cold process, then every cell's first warm one...
        for cell in cells:
            result, wall, stderr = child(root, cache[cell], "first", *cell)
            cold[cell], means[cell], why[cell] = wall, result["mean"], cache_warning(stderr)
            starts.append(result["numba"])
        for _ in range(args.warm):
            for cell in cells:
                before = cache_files(cache[cell])
                result, wall, _ = child(root, cache[cell], "first", *cell)
                after = cache_files(cache[cell])
                warm[cell].append((wall, result["first"]))
                added[cell].append((after[0] - before[0], after[1] - before[1]))
                starts.append(result["numba"])
        steady, _, _ = child(root, os.path.join(root, "cache", "steady"), "steady",
                          json.dumps(cells), str(args.rounds))
        times = dict(zip(cells, steady["times"]))
        for cell, mean in zip(cells, steady["means"]):
            if mean != means[cell]:
                print(f"# warning: {cell} mean {mean!r} in the steady process, {means[cell]!r} cold")
        # staleness: edit the engine's BIAS, run each cached composition on its warm cache
        engine = os.path.join(root, "pkg", "toy", "engine.py")
        with open(engine) as handle:
            text = handle.read()
        with open(engine, "w") as handle:
            handle.write(text.replace("BIAS = 0.0", "BIAS = 1.0"))
        stale = {}
        for cell in cells:
            result, _, _ = child(root, cache[cell], "first", *cell)
            shift = result["mean"] - means[cell]
            stale[cell] = "fresh" if abs(shift - 1.0) < 1e-9 else (
                "STALE" if shift == 0 else f"shift {shift:.3g}")
        print_table(cells, cold, warm, added, times, means, stale, why, starts, args)
    finally:
        if args.keep:
            print(f"# kept {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)
    print(f"# whole run {time.perf_counter() - started:.0f} s")


def print_table(cells, cold, warm, added, times, means, stale, why, starts, args):
    samples = WIDTH * HEIGHT * SPP
    starts = sorted(starts)
    print(f"# cold/warm: wall s of a fresh process (numba's import alone: median "
          f"{starts[len(starts) // 2]:.2f} s); warm: best of {args.warm} processes, "
          f"[after numba's import]; added: cache files (KB) each warm process wrote; "
          f"ns/sample: best of {args.rounds} rounds (range), alternating; engine edited: "
          f"a fresh process after BIAS changed in engine.py; numba: cannot cache: its warning "
          f"in the cold process")
    header = ("composition", "sampler", "cold s", "warm s [after import]", "added on warm",
              "ns/sample best (range)", "x inlined", "engine edited", "numba: cannot cache")
    rows = []
    for cell in cells:
        composition, sampler = cell
        best_warm = min(warm[cell])
        best = min(times[cell]) / samples * 1e9
        low, high = (min(times[cell]) / samples * 1e9, max(times[cell]) / samples * 1e9)
        base = min(times[("inlined", sampler)]) / samples * 1e9
        rows.append((composition, sampler, f"{cold[cell]:.2f}",
                     f"{best_warm[0]:.2f} [{best_warm[1]:.2f}]",
                     ", ".join(f"{n} ({size / 1024:.0f})" for n, size in added[cell]),
                     f"{best:.2f} ({low:.2f}-{high:.2f})", f"{best / base:.2f}",
                     stale[cell], why[cell]))
    widths = [max(len(str(r[i])) for r in rows + [header]) for i in range(len(header))]

    def line(r):
        return "| " + " | ".join(str(v).ljust(w) for v, w in zip(r, widths)) + " |"
    print(line(header))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))
    agree = all(means[(c, s)] == means[("inlined", s)] for c, s in cells)
    print(f"# per-pixel means identical across compositions: {'yes' if agree else 'NO'} "
          f"({', '.join(f'{s} {means[(COMPOSITIONS[-1], s)]:.6f}' for s in SAMPLERS)})")


if __name__ == "__main__":
    main()
