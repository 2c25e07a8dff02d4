"""Time every command of the README's tour and of docs/tutorial.md, read from the files
themselves (every one within 20 s on the project's 2-core machine).

Each runs as written, in order, in one empty temporary folder: every file a command
reads, an earlier line made (``samplab scenes --show NAME > my-scene.toml``, ``samplab
sweep --example > my-sweep.toml``), from the installed package alone, as a wheel user
would (the tour once read the repository's docs/scenes and raytrace/scenes).
tests/house/test_tour.py runs the same list and fails on a non-zero exit; this prints each
command's seconds.

    python benchmarks/tour.py [--only SUBSTRING]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_SECONDS = 20.0


def _shell_blocks(text):
    return re.findall(r"```sh\n(.*?)```", text, re.S)


def tour_commands():
    """[(source, command line)] of the README tour, then the tutorial, in order."""
    readme = (ROOT / "README.md").read_text()
    tour = readme[readme.index("## A short tour"):]
    tour = tour[:tour.index("\n## ", 3)]
    commands = []
    for block in _shell_blocks(tour):
        for line in block.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith("samplab "):
                commands.append(("README.md", line))
    tutorial = (ROOT / "docs" / "tutorial.md").read_text()
    for block in _shell_blocks(tutorial):
        for line in block.splitlines():
            line = line.split("  #")[0].strip()
            if line.startswith(".venv/bin/samplab ") or line.startswith("cp "):
                commands.append(("docs/tutorial.md", line))
    return commands


def argv(command):
    """(argument list, file its stdout goes to or None) to run ``command`` with this
    interpreter's samplab; ``> FILE`` at the end is the shell's redirection."""
    words = shlex.split(command)
    target = None
    if len(words) > 2 and words[-2] == ">":
        words, target = words[:-2], words[-1]
    if words[0] == "cp":
        return words, target
    return [sys.executable, "-m", "analysis.cli", *words[1:]], target


def run(command, folder, timeout=900):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    words, target = argv(command)
    start = time.perf_counter()
    done = subprocess.run(words, cwd=folder, capture_output=True, text=True,
                          timeout=timeout, env=env)
    if target is not None:
        Path(folder, target).write_text(done.stdout)
    return done, time.perf_counter() - start


def _cpu():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default=None, help="run the commands containing this text")
    options = parser.parse_args()
    print(f"# tour commands, {_cpu()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    print(f"| source | command | seconds | within {TARGET_SECONDS:g} s |\n|---|---|---|---|")
    slow = 0
    with tempfile.TemporaryDirectory() as folder:
        for source, command in tour_commands():
            if options.only and options.only not in command:
                continue
            done, seconds = run(command, folder)
            ok = "yes" if seconds <= TARGET_SECONDS else "**no**"
            slow += seconds > TARGET_SECONDS
            status = "" if done.returncode == 0 else f" (exit {done.returncode})"
            print(f"| {source} | `{command}` | {seconds:.1f}{status} | {ok} |", flush=True)
    print(f"\n{slow} command(s) over {TARGET_SECONDS:g} s")


if __name__ == "__main__":
    main()
