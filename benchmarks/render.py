"""Primary rays per second and reference times at 256 x 256.

- render: checker-pinhole and rect-defocus, 64 spp, jittered / shuffled, sample
  generation included (best of 3), with 1 thread and with all cores, on the numpy
  engine (the reference implementation) and the compiled one, with their ratio;
- reference: the exact reference of both scenes at 256 x 256 (target < 10 s each);
- start-up: `samplab render` of rect-lens from a fresh process on each engine at
  2^16 .. 2^23 rays, around where `engine='auto'` switches (`NUMBA_MIN_RAYS`, 2^21), and
  the same renders in a warm process;
- memory: with --memory, a 1024 x 1024 render at 256 spp and the process's peak RSS
  (target < 2 GiB).
Run:
    python benchmarks/render.py [--memory]
"""

from __future__ import annotations

import os
import resource
import sys
import time

import _path  # noqa: F401  (must precede the samplers import)

import raytrace  # noqa: E402
from _path import best_of  # noqa: E402
from raytrace.scene import variant  # noqa: E402


def at_resolution(name, columns, rows):
    return variant(name, resolution=[columns, rows])


def engine_crossover():
    """Fresh-process wall time of `samplab render` on each engine, and warm in-process
    render times, from 2^16 to 2^23 rays (jittered, rect-lens)."""
    import math
    import subprocess
    import tempfile

    from raytrace.engine.choice import NUMBA_MIN_RAYS
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "peer_scenes", "rect-lens.toml")
    print(f"engine start-up (rect-lens, jittered; 'auto' switches at 2^{math.log2(NUMBA_MIN_RAYS):.0f} "
          "rays in a fresh process, at once in a warm one):")
    with tempfile.TemporaryDirectory() as tmp:
        for side, spp in ((128, 4), (256, 4), (512, 4), (512, 8), (512, 16), (512, 32)):
            walls = {}
            for engine in ("numpy", "numba"):
                command = [sys.executable, "-m", "analysis.cli", "render", "--scene", path,
                           "--resolution", f"{side}x{side}", "--spp", str(spp), "--sampler",
                           "jittered", "--engine", engine, "-o", os.path.join(tmp, "out.npy")]
                walls[engine] = best_of(lambda: subprocess.run(command, check=True, capture_output=True))
            scene = at_scene(path, side)
            raytrace.render(scene, "jittered", spp, rng=0, engine="numba")
            warm = {engine: best_of(lambda: raytrace.render(scene, "jittered", spp, rng=1, engine=engine))
                    for engine in ("numpy", "numba")}
            rays = side * side * spp
            print(f"  2^{math.log2(rays):4.1f} rays: fresh numpy {walls['numpy']:.2f} s, numba "
                  f"{walls['numba']:.2f} s; warm numpy {warm['numpy'] * 1e3:.0f} ms, numba "
                  f"{warm['numba'] * 1e3:.0f} ms")


def at_scene(path, side):
    import dataclasses

    scene = raytrace.scene.load_scene(path)
    return dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(side, side)))


def main():
    cores = os.cpu_count() or 1
    rays = 256 * 256 * 64
    print(f"256 x 256, 64 spp, jittered / shuffled ({rays / 1e6:.1f} M rays), {cores} cores")
    for name in ("checker-pinhole", "rect-defocus"):
        scene = at_resolution(name, 256, 256)
        raytrace.render(scene, "jittered", 64, rng=0, engine="numba")      # compile / load cache
        for workers in (1, cores):
            times = {engine: best_of(lambda: raytrace.render(scene, "jittered", 64, rng=0,
                                                             workers=workers, engine=engine))
                     for engine in ("numpy", "numba")}
            print(f"  render {name:<16} workers={workers}: numpy {rays / times['numpy'] / 1e6:5.1f}, "
                  f"numba {rays / times['numba'] / 1e6:5.1f} M rays/s "
                  f"({times['numpy'] / times['numba']:.1f}x)")
    for name in ("checker-pinhole", "rect-defocus"):
        scene = at_resolution(name, 256, 256)
        start = time.perf_counter()
        ref = raytrace.reference(scene)
        t = time.perf_counter() - start
        print(f"  reference {name:<16} {t:6.2f} s  exact={ref.exact}  max bound {ref.max_bound:.3g}"
              f"  mean bound {ref.bound.mean():.2g}   (target < 10 s)")
    engine_crossover()
    if "--memory" in sys.argv:
        scene = at_resolution("checker-pinhole", 1024, 1024)
        start = time.perf_counter()
        raytrace.render(scene, "jittered", 256, rng=0)
        t = time.perf_counter() - start
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20
        print(f"  1024 x 1024 x 256 spp: {t:.1f} s, peak RSS {peak:.2f} GiB   (target < 2 GiB)")


if __name__ == "__main__":
    main()
