"""A loop of default calls, like for like: `raytrace.render(scene)` against `mi.render`.

What a user gets by default: in a fresh process, 40 calls of samplab's
`raytrace.render(scene, rng=i)` (the default sampler 'jittered', 16 spp and engine
'auto', which starts on numpy and moves to the compiled kernels once the process's
renders reach 2^21 rays) and 40 of Mitsuba 3's `mi.render(scene, spp=16, seed=i)` with
its `stratified` sampler (`llvm_ad_mono`), on one peer scene at 256 x 256, alternating
in blocks of 5 calls. Each scene gets its own fresh processes (a process that has
rendered one scene has already paid samplab's kernel load and would hide it in the
next), and the block order alternates between processes. Both programs import before
the loop; what either compiles or loads on its first calls counts.

Caches: samplab's compiled kernels are cached on disk by numba, Mitsuba's by drjit
(under $HOME/.drjit). Like for like is both warm, the default: one unmeasured process
first fills both caches. ``--cold`` clears drjit's cache before every process (what a
first run after installing Mitsuba pays; samplab's cache stays warm, so that ratio
favours samplab and is printed as a second reading, not the comparison).

Prints, per scene, each process's two loop totals and their ratio (Mitsuba / samplab,
> 1: samplab faster), then the median ratio with its range, and the first and best
call of each program. Run with the peers' environment:

    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so HOME=build/peers-home \\
        .venv-peers/bin/python benchmarks/default_loop.py [--processes 5] [--cold]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

import _path  # noqa: F401  (must precede the samplers import)
from _path import load_local

CALLS, BLOCK = 40, 5
SCENES = ("checker-horizon", "rect-lens")


def child(scene_name, samplab_first):
    """One fresh process: both loops on one scene; per-call seconds as JSON on stdout."""
    import mitsuba as mi

    mi.set_variant("llvm_ad_mono")
    import raytrace

    scene = load_local("peers").load_peer_scene(scene_name)
    peer = load_local("mitsuba_adapter").load(scene, "stratified", 16)
    ours, theirs = [], []

    def samplab_block(start):
        for i in range(start, start + BLOCK):
            t = time.perf_counter()
            raytrace.render(scene, rng=i)
            ours.append(time.perf_counter() - t)

    def mitsuba_block(start):
        for i in range(start, start + BLOCK):
            t = time.perf_counter()
            mi.render(peer, spp=16, seed=i).numpy()
            theirs.append(time.perf_counter() - t)

    blocks = (samplab_block, mitsuba_block) if samplab_first else (mitsuba_block, samplab_block)
    for start in range(0, CALLS, BLOCK):
        for block in blocks:
            block(start)
    print(json.dumps({"samplab": ours, "mitsuba": theirs}))


def run_process(scene_name, samplab_first):
    command = [sys.executable, os.path.abspath(__file__), "--child", scene_name,
               "--samplab-first" if samplab_first else "--mitsuba-first"]
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--processes", type=int, default=5, help="fresh processes a scene")
    parser.add_argument("--cold", action="store_true", help="clear drjit's kernel cache before each")
    parser.add_argument("--child", help=argparse.SUPPRESS)
    parser.add_argument("--samplab-first", dest="samplab_first", action="store_true",
                        help=argparse.SUPPRESS)
    parser.add_argument("--mitsuba-first", dest="samplab_first", action="store_false",
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.child, args.samplab_first)
        return
    if args.processes < 1:
        parser.error(f"--processes must be at least 1, got {args.processes}")
    import mitsuba
    import numba
    import numpy

    drjit_cache = os.path.join(os.path.expanduser("~"), ".drjit")
    cpu = load_local("peers").cpu_name()
    caches = "drjit's cache cleared before each process" if args.cold else "both caches warm"
    print(f"# a loop of {CALLS} default calls, 256 x 256, 16 spp, {cpu}; mitsuba "
          f"{mitsuba.__version__}, numba {numba.__version__}, numpy {numpy.__version__}; "
          f"{caches}; {args.processes} fresh processes a scene")
    print("| scene | process | first | samplab loop s | Mitsuba loop s | Mitsuba / samplab "
          "| samplab first / best call s | Mitsuba first / best call s |")
    print("|---|---|---|---|---|---|---|---|")
    summary = []
    for name in SCENES:
        if not args.cold:
            run_process(name, True)                        # fills both caches, not counted
        ratios = []
        for k in range(args.processes):
            if args.cold:
                shutil.rmtree(drjit_cache, ignore_errors=True)
            times = run_process(name, k % 2 == 0)
            ours, theirs = times["samplab"], times["mitsuba"]
            ratios.append(sum(theirs) / sum(ours))
            print(f"| {name} | {k + 1} | {'samplab' if k % 2 == 0 else 'Mitsuba'} "
                  f"| {sum(ours):.2f} | {sum(theirs):.2f} | {ratios[-1]:.2f} "
                  f"| {ours[0]:.3f} / {min(ours):.4f} | {theirs[0]:.3f} / {min(theirs):.4f} |",
                  flush=True)
        summary.append((name, ratios))
    for name, ratios in summary:
        print(f"{name}: Mitsuba / samplab median {statistics.median(ratios):.2f} "
              f"(range {min(ratios):.2f}-{max(ratios):.2f}, {len(ratios)} processes)")


if __name__ == "__main__":
    main()
