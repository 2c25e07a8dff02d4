"""Two checkouts of samplab side by side: error tables and rays per second, like for like.

Each tree runs in its own process (its packages first on sys.path), the speed rounds
alternating which tree goes first, so that both see the same machine:

- errors: `analysis.table.error_table` on rect-defocus and checker-tilted (or
  ``--error-scenes``), uniform, jittered, multijitter and sobol-owen (or
  ``--error-samplers``, name:strategy) at 4 and 16 spp (``--error-spp``), 48 trials
  (``--trials``), seed 0; the table
  gives each RMSE with its standard error and their difference in standard errors;
- speed: 256 x 256 renders of the peer scenes (compiled engine, default workers; or
  ``--engine numpy``, a 64 x 64 window of them),
  uniform, jittered, nrooks and multijitter (or ``--samplers``; screen samplers with
  strategy joint) at 16 and 256 spp; best of 3 renders per round, 3 rounds, best over
  the rounds.

Run, for example, against an earlier commit:
    git worktree add /tmp/before 6ead29a
    python benchmarks/before_after.py /tmp/before        # the after tree: this checkout
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

ERRORS = r'''
import json, sys
sys.path.insert(0, sys.argv[1])
from analysis.table import error_table
out = {}
for scene in sys.argv[4].split(","):
    if scene in ("checker-horizon", "rect-lens"):
        scene = sys.argv[2] + f"/benchmarks/peer_scenes/{scene}.toml"
    for spec in sys.argv[3].split(","):
        sampler, _, strategy = spec.partition(":")
        r = error_table(scene, [sampler], [int(v) for v in sys.argv[5].split(",")],
                        int(sys.argv[6]), strategies=[strategy or "shuffled"], seed=0,
                        progress=False)
        out.setdefault(scene.split("/")[-1], []).extend(
            (f"{row['sampler']}:{row['strategy']}", row["spp"], row["rmse"], row["rmse_se"])
            for row in r["rows"])
print(json.dumps(out))
'''

SPEED = r'''
import json, sys, time
sys.path.insert(0, sys.argv[1])
import raytrace
out = {}
for scene in ["checker-horizon", "rect-lens"]:
    path = sys.argv[2] + f"/benchmarks/peer_scenes/{scene}.toml"
    for spec in sys.argv[3].split(","):
        # 'name:strategy' picks the strategy; screen samplers default to joint
        sampler, _, strategy = spec.partition(":")
        strategy = strategy or ("joint" if sampler in ("zsobol", "zsobol-joint", "dithered")
                                else "shuffled")
        for spp in (16, 256):
            # the numpy engine on a 64 x 64 window (it is ~20x slower a ray)
            region = None if sys.argv[4] == "numba" else (96, 96, 160, 160)
            pixels = 256 * 256 if region is None else 64 * 64
            raytrace.render(path, sampler, spp, rng=0, engine=sys.argv[4], strategy=strategy,
                            region=region)
            best = 1e9
            for r in range(3):
                t = time.perf_counter()
                raytrace.render(path, sampler, spp, rng=r + 1, engine=sys.argv[4], strategy=strategy,
                                region=region)
                best = min(best, time.perf_counter() - t)
            out[f"{scene}|{spec}|{spp}"] = pixels * spp / best / 1e6
print(json.dumps(out))
'''


def run_in(tree, script, *extra):
    done = subprocess.run([sys.executable, "-c", script, str(tree), str(ROOT), *extra], capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="the checkout to compare against")
    parser.add_argument("after", type=Path, nargs="?", default=ROOT, help="default: this checkout")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--samplers", default="uniform,jittered,nrooks,multijitter",
                        help="samplers of the speed rounds, name or name:strategy (screen samplers render joint)")
    parser.add_argument("--skip-errors", action="store_true", help="only the speed rounds")
    parser.add_argument("--engine", default="numba", choices=("numba", "numpy"),
                        help="engine of the speed rounds (numpy: a 64 x 64 window)")
    parser.add_argument("--error-samplers", default="uniform,jittered,multijitter,sobol-owen",
                        help="samplers of the error tables, name or name:strategy")
    parser.add_argument("--error-scenes", default="rect-defocus,checker-tilted",
                        help="scenes of the error tables (checker-horizon, rect-lens: the peer scenes)")
    parser.add_argument("--error-spp", default="4,16", help="sample counts of the error tables")
    parser.add_argument("--trials", type=int, default=48, help="trials of the error tables")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from peers import cpu_name

    print(f"# before {args.before} against after {args.after}, {cpu_name()}\n")
    before, after = ({}, {}) if args.skip_errors else (
        run_in(tree, ERRORS, args.error_samplers, args.error_scenes, args.error_spp, str(args.trials))
        for tree in (args.before, args.after))
    if before:
        print("| scene | sampler | spp | RMSE before | RMSE after | difference / SE |")
        print("|---|---|---|---|---|---|")
    for scene in before:
        for (name, spp, r0, e0), (_, _, r1, e1) in zip(before[scene], after[scene]):
            print(f"| {scene} | {name} | {spp} | {r0:.5f} ± {e0:.5f} | {r1:.5f} ± {e1:.5f} | "
                  f"{(r1 - r0) / (e0 ** 2 + e1 ** 2) ** 0.5:+.1f} |")
    speeds = {"before": [], "after": []}
    for round_ in range(args.rounds):
        order = [("before", args.before), ("after", args.after)]
        for which, tree in order if round_ % 2 == 0 else order[::-1]:
            speeds[which].append(run_in(tree, SPEED, args.samplers, args.engine))
    if not args.rounds:
        return
    print("\n| scene | sampler | spp | before (M rays/s) | after (M rays/s) | after / before |")
    print("|---|---|---|---|---|---|")
    for key in speeds["before"][0]:
        b, a = (max(d[key] for d in speeds[w]) for w in ("before", "after"))
        scene, sampler, spp = key.split("|")
        print(f"| {scene} | {sampler} | {spp} | {b:.1f} | {a:.1f} | {a / b:.2f} |")


if __name__ == "__main__":
    main()
