"""Start-up of the command line and the packages, two checkouts side by side.

`samplab --help`, ``import analysis`` and ``import raytrace``, each a fresh interpreter
with the tree's packages first on sys.path (run from ``/``, so no folder shadows them),
the rounds alternating which tree goes first; prints the best and median ms of each and
the ratio of the best times. Without a before tree it times this checkout alone.

Run, for example, against an earlier commit:
    git worktree add /tmp/before ee6fd1f
    python benchmarks/startup.py /tmp/before        # the after tree: this checkout
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = {
    "samplab --help": "from analysis.cli import main; main(['--help'])",
    "import analysis": "import analysis",
    "import raytrace": "import raytrace",
}


def cpu_name():
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", nargs="?", help="a checkout to compare with (a git worktree)")
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args(argv)
    trees = {"after": str(ROOT)}
    if args.before:
        trees = {"before": str(Path(args.before).resolve()), **trees}
    times = {(tree, case): [] for tree in trees for case in CASES}
    order = list(trees.items())
    # bytecode written as an installed package has it: a stale .pyc costs a compile a run
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    for tree, path in order:                     # a round unmeasured: every .pyc written
        for code in CASES.values():
            subprocess.run([sys.executable, "-c", code], env={**env, "PYTHONPATH": path},
                           cwd="/", check=True, stdout=subprocess.DEVNULL)
    for round_ in range(args.rounds):
        for case, code in CASES.items():
            for tree, path in (order if round_ % 2 == 0 else order[::-1]):
                start = time.perf_counter()
                subprocess.run([sys.executable, "-c", code], env={**env, "PYTHONPATH": path},
                               cwd="/", check=True, stdout=subprocess.DEVNULL)
                times[(tree, case)].append(time.perf_counter() - start)
    print(f"# start-up, {cpu_name()}, Python {platform.python_version()}, {args.rounds} "
          "alternating rounds; ms: best (median)")
    for case in CASES:
        cells = [f"{tree} {min(times[(tree, case)]) * 1e3:6.1f} "
                 f"({statistics.median(times[(tree, case)]) * 1e3:5.1f})" for tree in trees]
        ratio = ""
        if "before" in trees:
            ratio = f"  after/before {min(times[('after', case)]) / min(times[('before', case)]):.2f}"
        print(f"{case:<16} " + "  ".join(cells) + ratio)


if __name__ == "__main__":
    main()
