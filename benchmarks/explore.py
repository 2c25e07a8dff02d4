"""`samplab explore` through a real browser: seconds from a widget change to the new table.

Starts the server (`--width 64`, 16 spp: a 64 x 43 scene), drives Debian's chromium with
Playwright (tests/explore_driver.py), and times each change from the keystroke that
commits it to the moment the page shows the finished request; changes alternate the
sampler and the spp. Writes the docs' screenshot (docs/explore.png, 1280 x 720).

    python benchmarks/explore.py [--changes 20]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

from explore_driver import browser_page, change, served, settled  # noqa: E402
from peers import cpu_name  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--changes", type=int, default=20)
    parser.add_argument("--screenshot", default=str(ROOT / "docs" / "explore.png"))
    args = parser.parse_args(argv)
    steps = [("right", "multijitter"), ("spp", 64), ("right", "sobol-owen"), ("spp", 16),
             ("right", "jittered"), ("left", "nrooks"), ("left", "uniform")]
    with served("--samplers", "uniform,jittered", "--spp", "16", "--width", "64") as (url, _):
        with browser_page(url) as (page, _):
            settled(page, 0, timeout=120)
            seconds = []
            for i in range(args.changes):
                which, value = steps[i % len(steps)]
                start = time.perf_counter()
                error = change(page, which, value)
                took = time.perf_counter() - start
                if error:
                    raise RuntimeError(f"{which}={value}: {error}")
                seconds.append(took)
            change(page, "right", "multijitter")
            page.screenshot(path=args.screenshot)
    print(f"# samplab explore through chromium, {cpu_name()}, 64 x 43 px, 8 trials a row")
    print(f"{len(seconds)} changes (sampler or spp): median {statistics.median(seconds):.3f} s, "
          f"best {min(seconds):.3f} s, worst {max(seconds):.3f} s")
    print(f"screenshot: {args.screenshot}")


if __name__ == "__main__":
    main()
