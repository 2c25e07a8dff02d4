"""The compiled kernel against this CPU's measured mul+add bound, and where a ray's time goes.

- bound: the fastest rate at which numba's code does independent multiplies and adds
  here (a vectorisable loop of 16 multiplies and 17 adds per element on an L1-resident
  block, with samplab's compile options: no fast-math, so no fused multiply-adds);
- kernel: the camera and checkerboard blocks of `raytrace.engine.blocks` on 1024 lens
  samples of checker-horizon, then the whole compiled render per ray, and the share
  of the bound each reaches: (mul and add operations a ray needs) x (time per
  operation at the bound) / (measured time per ray);
- draws: what one Philox4x32-10 call (the four uniforms of a ray, drawn inside the
  kernel) costs.
Run:
    python benchmarks/kernel.py
"""

from __future__ import annotations

import _path  # noqa: F401  (must precede the samplers import)
from _path import best_of, load_local  # noqa: E402
import numpy as np  # noqa: E402

from samplers.kernels import jit, philox4x32_words  # noqa: E402

# Multiplies and adds (subtractions included) per ray, counted in the source of
# raytrace/engine/blocks.py for a thin lens with the concentric map and a checkerboard:
# direction 8, concentric map 42 (of which fdlibm's sin and cos polynomials 33), focus
# 2; plane hit 11, along and across 13 each, check index 3, parity 3. Not counted: 2
# divisions, 3 floors, comparisons and selects.
CAMERA_OPS, CHECKER_OPS = 52, 43


@jit
def _muladd(x, out, reps):
    for _ in range(reps):
        for j in range(x.shape[0]):
            v = x[j]
            a = v * 1.0000001 + 0.5
            b = v * 0.9999999 + 0.25
            a = a * 0.999 + 0.125
            b = b * 1.001 + 0.0625
            a = a * 0.998 + 0.03
            b = b * 1.002 + 0.01
            a = a * 0.997 + 0.02
            b = b * 1.003 + 0.04
            a = a * 0.996 + 0.05
            b = b * 1.004 + 0.06
            a = a * 0.995 + 0.07
            b = b * 1.005 + 0.08
            a = a * 0.994 + 0.09
            b = b * 1.006 + 0.1
            a = a * 0.993 + 0.11
            b = b * 1.007 + 0.12
            out[j] = a + b


def op_time():
    """Seconds per multiply or add at numba's best rate on one core."""
    x, out = np.random.default_rng(0).random(1024), np.empty(1024)
    _muladd(x, out, 1)
    reps = 20000
    return best_of(lambda: _muladd(x, out, reps)) / (reps * 1024 * 33)


def main():
    from raytrace import render
    from raytrace.engine import blocks as engine_blocks
    from raytrace.engine.params import camera_parameters, checkerboard_parameters
    from raytrace.camera import ThinLensCamera
    from raytrace.worlds import world_in_camera

    peers = load_local("peers")
    print(f"CPU: {peers.cpu_name()}")
    per_op = op_time()
    print(f"mul+add bound: {per_op * 1e9:.4f} ns per operation ({1e-9 / per_op:.1f} G/s, one core)")
    scene = peers.load_peer_scene("checker-horizon")
    camera = ThinLensCamera(scene.camera)
    world = world_in_camera(scene.world, camera)
    cam, board = camera_parameters(camera), checkerboard_parameters(world)
    n = 1024
    rows = np.random.default_rng(1).random((13, n))
    rows[11:] = np.floor(rows[11:] * 256)

    def blocks():
        dz = engine_blocks.camera_block(rows[0], rows[1], rows[2], rows[3], n, rows[11], rows[12],
                                        cam, rows[5], rows[6], rows[7], rows[8])
        engine_blocks.checker_block(rows[5], rows[6], rows[7], rows[8], dz, n, board, 0.0, rows[9])
    blocks()
    reps = 2000
    per_sample = best_of(lambda: [blocks() for _ in range(reps)]) / (reps * n)
    bound = (CAMERA_OPS + CHECKER_OPS) * per_op
    print(f"camera + checkerboard blocks: {per_sample * 1e9:.2f} ns a ray; bound "
          f"{bound * 1e9:.2f} ns ({CAMERA_OPS + CHECKER_OPS} operations): {bound / per_sample:.0%}")
    spp, rays = 256, 256 * 256 * 256
    render(scene, "uniform", spp, rng=0, engine="numba", workers=1)
    whole = best_of(lambda: render(scene, "uniform", spp, rng=1, engine="numba", workers=1)) / rays
    philox_calls(10)
    calls = 1 << 22
    per_call = best_of(lambda: philox_calls(calls)) / calls
    from samplers import philox4x32

    block = np.arange(1 << 16, dtype=np.uint64)
    numpy_call = best_of(lambda: philox4x32(block, 7, 0, 0, 1, 2)) / len(block)
    gen = np.random.default_rng(0)
    pcg64 = best_of(lambda: gen.random(4 * len(block))) / len(block)
    print(f"the numpy engine's Philox4x32-10: {numpy_call * 1e9:.1f} ns a call of four words "
          f"(2^16 calls at once), numpy's PCG64 {pcg64 * 1e9:.1f} ns for four float64")
    print(f"whole render (uniform, 256 x 256 x 256 spp, one thread, its samples drawn in the "
          f"kernel): {whole * 1e9:.2f} ns a ray, {bound / whole:.0%} of the bound; of it one "
          f"Philox4x32-10 call (a ray's four uniforms) {per_call * 1e9:.2f} ns")


@jit
def philox_calls(count):
    """``count`` Philox4x32-10 calls as the kernel makes them (counter: sample, pixel)."""
    total = np.uint64(0)
    key0, key1, zero = np.uint64(0x12345678), np.uint64(0x9ABCDEF0), np.uint64(0)
    for i in range(count):
        w0, w1, w2, w3 = philox4x32_words(np.uint64(i & 255), np.uint64(i >> 8), zero, zero, key0, key1)
        total ^= w0 ^ w1 ^ w2 ^ w3
    return total


if __name__ == "__main__":
    main()
