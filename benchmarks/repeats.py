"""How many timed repeats a trial's render needs: the demo's table (checker-front, every
sampler, 16 spp, 16 trials, one worker) with a trial's repeats capped at 32 and at
`analysis.timing.MAX_REPEATS`, the rounds alternating. Prints each cap's table time, how
far a row's seconds move between rounds (max/min), and the ratio of the two caps' row
seconds: a smaller cap is enough when the rows read the same and move no more.

Run:
    python benchmarks/repeats.py [--rounds 4]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import _path  # noqa: F401  (must precede the samplers import)

import raytrace  # noqa: E402
from analysis import timing  # noqa: E402
from analysis.table import error_table  # noqa: E402

BEFORE = 32


def table(cap):
    """(seconds the table took, {sampler: row seconds}) with repeats capped at ``cap``."""
    timing.steady_seconds.__kwdefaults__["max_repeats"] = cap
    start = time.perf_counter()
    result = error_table("checker-front", None, [16], 16, seed=0, workers=1)
    return time.perf_counter() - start, {r["sampler"]: r["seconds"] for r in result["rows"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=4)
    rounds = parser.parse_args().rounds
    caps = (BEFORE, timing.MAX_REPEATS)
    with open("/proc/cpuinfo") as handle:
        cpu = next((line.split(":", 1)[1].strip() for line in handle
                    if line.startswith("model name")), platform.machine())
    engine = timing.table_engine(raytrace.load_scene("checker-front"))
    print(f"{cpu}, {os.cpu_count()} cores; every row on engine {engine}")
    table(BEFORE)                                # kernels loaded, every case met once
    runs = {cap: [] for cap in caps}
    for round_ in range(rounds):
        for cap in (caps if round_ % 2 == 0 else caps[::-1]):
            runs[cap].append(table(cap))
    timing.steady_seconds.__kwdefaults__["max_repeats"] = timing.MAX_REPEATS
    for cap in caps:
        walls = [wall for wall, _ in runs[cap]]
        spread = [max(r[s] for _, r in runs[cap]) / min(r[s] for _, r in runs[cap])
                  for s in runs[cap][0][1]]
        print(f"at most {cap:2d} repeats: table {min(walls):.2f}-{max(walls):.2f} s; a row's "
              f"seconds max/min over {rounds} rounds: median {statistics.median(spread):.2f}, "
              f"worst {max(spread):.2f}")
    medians = {cap: {s: statistics.median(r[s] for _, r in runs[cap]) for s in runs[cap][0][1]}
               for cap in caps}
    ratios = sorted(medians[caps[1]][s] / medians[caps[0]][s] for s in medians[caps[0]])
    print(f"row seconds, {caps[1]} / {caps[0]} repeats: median {statistics.median(ratios):.2f}, "
          f"range {ratios[0]:.2f}-{ratios[-1]:.2f}")


if __name__ == "__main__":
    main()
