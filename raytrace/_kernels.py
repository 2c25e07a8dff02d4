"""Compiled pixel kernels (numba): camera samples to pixel means in one pass.

The numpy path in `camera.ThinLensCamera.camera_rays` and `worlds.shade_*` is the
reference implementation. These kernels repeat its arithmetic operation for operation
(same order; no fast-math, so no fused multiply-adds), with two exceptions that change
no result beyond the last bit: the concentric map's sin and cos are fdlibm's
polynomials (within one ulp of libm) and a division by a power of two is the exact
multiplication by its reciprocal. Samples go through in blocks of about 1024, held in
one scratch array, so that LLVM vectorises the camera and shading loops. Tests check
that both engines give the same images to 1e-12. For small renders, where numba's
import would cost more than it saves, the renderer stays on numpy (`_compiled`).
"""

from __future__ import annotations

import math

import numpy as np

from samplers.kernels import jit as _jit

from .worlds import DEPTH_TIE
from samplers import balanced_factors
from samplers.kernels import available, drop_stale_caches

from ._fill import fill_owen as _fill_owen, fill_samples as _fill_samples
from ._fill import fill_owen_streams as _fill_owen_streams, fill_strata as _fill_strata
from ._fill_streams import fill_streams as _fill_streams
from ._fill_arrays import fill_array_streams as _fill_array_streams
from .engine.params import (APERTURES, camera_parameters, checkerboard_parameters,  # noqa: F401
                             rectangle_parameters)

_KEEP = 1.0 - DEPTH_TIE          # worlds.shade_rectangles' tie rule
# numba keys a kernel's cache by its own file alone; these compile in the fills' and worlds'
drop_stale_caches(__file__, ("_fill*.py", "_kernels.py", "worlds.py"), "raytrace-kernels")


# fdlibm's minimax kernels for sin and cos on [-pi/4, pi/4] (k_sin.c, k_cos.c): within
# 1 ulp of libm there (checked in the tests), and free of calls and branches, so the
# concentric map costs a few multiply-adds instead of two libm calls.
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@_jit(inline=True)
def _sin_quarter(x):
    """sin(x) for |x| <= pi/4."""
    z = x * x
    return x + x * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))


@_jit(inline=True)
def _cos_quarter(x):
    """cos(x) for |x| <= pi/4."""
    z = x * x
    hz = 0.5 * z
    w = 1.0 - hz
    return w + (((1.0 - w) - hz) + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6))))))


@_jit
def _camera_block(s0, s1, s2, s3, n, col, row, cam, ox, oy, dir_x, dir_y):
    """Rays of n camera samples as `ThinLensCamera.camera_rays` makes them: origins
    (ox, oy, 0) and directions (dir_x, dir_y, dz) into the scratch rows; returns dz.

    One straight loop per aperture, with selects instead of branches, so LLVM can
    vectorise it.
    """
    xmin, ymax, dx, dy, scale, d1 = cam[0], cam[1], cam[2], cam[3], cam[4], cam[5]
    radius, finite_focus, aperture = cam[6], cam[7], cam[8]
    for j in range(n):
        dir_x[j] = (xmin + (s0[j] + col[j]) * dx) * scale
        dir_y[j] = (ymax - (s1[j] + row[j]) * dy) * scale
        ox[j] = 0.0
        oy[j] = 0.0
    if aperture == 1.0:
        for j in range(n):
            ox[j] = s2[j] * (2.0 * radius) - radius
            oy[j] = s3[j] * (2.0 * radius) - radius
    elif aperture == 2.0:
        # samplers._disk.concentric_map: phi = pi/4 (b/a) on the wide wedges and
        # pi/2 - pi/4 (a/b) on the tall ones, where cos and sin swap roles
        for j in range(n):
            a = 2.0 * s2[j] - 1.0
            b = 2.0 * s3[j] - 1.0
            wide = abs(a) > abs(b)
            r = a if wide else b
            x = (math.pi / 4.0) * ((b if wide else a) / (a if wide else b))
            x = 0.0 if r == 0.0 else x
            c = _cos_quarter(x)
            sn = _sin_quarter(x)
            ox[j] = r * (c if wide else sn) * radius
            oy[j] = r * (sn if wide else c) * radius
    elif aperture == 3.0:
        for j in range(n):
            r = math.sqrt(s2[j])
            phi = 2.0 * math.pi * s3[j]
            ox[j] = r * math.cos(phi) * radius
            oy[j] = r * math.sin(phi) * radius
    if aperture != 0.0 and finite_focus == 1.0:
        for j in range(n):
            dir_x[j] = dir_x[j] - ox[j]
            dir_y[j] = dir_y[j] - oy[j]
    return -d1 * scale


@_jit
def _checker_block(ox, oy, dir_x, dir_y, dz, n, world, background, values):
    """`worlds.shade_checkerboard` for n rays into ``values``."""
    on, nx, ny, nz = world[0], world[1], world[2], world[3]
    ax, ay, az, oa = world[4], world[5], world[6], world[7]
    sx, sy, sz, os_ = world[8], world[9], world[10], world[11]
    size, v0, v1, extent, inverse = world[12], world[13], world[14], world[15], world[16]
    bounded = math.isfinite(extent)
    exact_inverse = inverse != 0.0
    for j in range(n):
        t = (on - (nx * ox[j] + ny * oy[j] + nz * 0.0)) / (nx * dir_x[j] + ny * dir_y[j] + nz * dz)
        along = ((ax * ox[j] + ay * oy[j] + az * 0.0) + t * (ax * dir_x[j] + ay * dir_y[j] + az * dz)) - oa
        across = ((sx * ox[j] + sy * oy[j] + sz * 0.0) + t * (sx * dir_x[j] + sy * dir_y[j] + sz * dz)) - os_
        hit = math.isfinite(t) & (t > 0.0)
        inside = (abs(along) <= extent) & (abs(across) <= extent)
        hit = hit & (inside | (not bounded))
        if exact_inverse:
            q = np.floor(along * inverse) + np.floor(across * inverse)
        else:
            q = np.floor(along / size) + np.floor(across / size)
        # q % 2.0 of a whole number, exactly (also beyond 2**53), without fmod's call
        value = v0 if q - 2.0 * np.floor(q * 0.5) == 0.0 else v1
        values[j] = value if hit else background


@_jit
def _rectangles_block(ox, oy, dir_x, dir_y, dz, n, times, timed, rects, background, best, values):
    """`worlds.shade_rectangles` for n rays into ``values`` (nearest hit wins; listed
    first wins at equal depth)."""
    for j in range(n):
        best[j] = math.inf
        values[j] = background
    for k in range(rects.shape[0]):
        nx, ny, nz = rects[k, 0], rects[k, 1], rects[k, 2]
        ux, uy, uz = rects[k, 3], rects[k, 4], rects[k, 5]
        vx, vy, vz = rects[k, 6], rects[k, 7], rects[k, 8]
        c_n, c_u, c_v = rects[k, 9], rects[k, 10], rects[k, 11]
        w_n, w_u, w_v, value = rects[k, 12], rects[k, 13], rects[k, 14], rects[k, 15]
        moving = timed and (w_n != 0.0 or w_u != 0.0 or w_v != 0.0)
        for j in range(n):
            cn = c_n + times[j] * w_n if moving else c_n
            cu = c_u + times[j] * w_u if moving else c_u
            cv = c_v + times[j] * w_v if moving else c_v
            t = (cn - (nx * ox[j] + ny * oy[j] + nz * 0.0)) / (nx * dir_x[j] + ny * dir_y[j] + nz * dz)
            a = ((ux * ox[j] + uy * oy[j] + uz * 0.0) + t * (ux * dir_x[j] + uy * dir_y[j] + uz * dz)) - cu
            b = ((vx * ox[j] + vy * oy[j] + vz * 0.0) + t * (vx * dir_x[j] + vy * dir_y[j] + vz * dz)) - cv
            closer = (t > 0.0) & (t < best[j] * _KEEP) & (abs(a) <= 1.0) & (abs(b) <= 1.0)
            best[j] = t if closer else best[j]
            values[j] = value if closer else values[j]


# Samples traced per block: long enough for vector loops to pay, short enough that the
# scratch rows (13 x 1024 doubles) stay in the L1/L2 cache.
BLOCK_SAMPLES = 1024
# scratch rows: pixel x, y, lens u, v, time, ox, oy, dir_x, dir_y, value, best t, col, row
_ROWS = 13


@_jit(inline=True)
def _block_values(scratch, n, cam, kind, world, rects, background, timed):
    """Trace the n samples in the scratch rows; their values end up in row 9."""
    dz = _camera_block(scratch[0], scratch[1], scratch[2], scratch[3], n, scratch[11],
                       scratch[12], cam, scratch[5], scratch[6], scratch[7], scratch[8])
    if kind == 0:
        _checker_block(scratch[5], scratch[6], scratch[7], scratch[8], dz, n, world,
                       background, scratch[9])
    else:
        _rectangles_block(scratch[5], scratch[6], scratch[7], scratch[8], dz, n, scratch[4],
                          timed, rects, background, scratch[10], scratch[9])


@_jit
def pairwise_sum(values, start, n):
    """values[start:start + n] summed as numpy sums a contiguous row (its pairwise
    summation: eight running sums over blocks of 8 up to 128 values, halves above),
    so a pixel's mean equals the numpy engine's ``values.mean(axis=1)`` bit for bit;
    the eight sums also free the loop from waiting on one accumulator."""
    if n < 8:
        total = -0.0
        for j in range(start, start + n):
            total += values[j]
        return total
    if n <= 128:
        r0, r1, r2, r3 = values[start], values[start + 1], values[start + 2], values[start + 3]
        r4, r5, r6, r7 = values[start + 4], values[start + 5], values[start + 6], values[start + 7]
        stop = start + n - n % 8
        for j in range(start + 8, stop, 8):
            r0 += values[j]
            r1 += values[j + 1]
            r2 += values[j + 2]
            r3 += values[j + 3]
            r4 += values[j + 4]
            r5 += values[j + 5]
            r6 += values[j + 6]
            r7 += values[j + 7]
        total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
        for j in range(stop, start + n):
            total += values[j]
        return total
    half = n // 2
    half -= half % 8
    return pairwise_sum(values, start, half) + pairwise_sum(values, start + half, n - half)


@_jit(inline=True)
def _reduce_block(scratch, first, count, spp, out):
    """Means of ``count`` pixels' consecutive spp values into out[first:first + count]."""
    values = scratch[9]
    for q in range(count):
        out[first + q] = pairwise_sum(values, q * spp, spp) / spp


SOURCE_SAMPLES, SOURCE_STRATA, SOURCE_OWEN, SOURCE_STREAMS, SOURCE_OWEN_STREAMS = 0, 1, 2, 3, 4
SOURCE_ARRAY_STREAMS = 5


@_jit
def _pixel_means(source, count, spp, samples, time_index, uniforms_pixel, uniforms_lens,
                 uniforms_time, lens_order, time_order, jittered, cells, counts, scales, digits,
                 seeds, lens, has_time, pixels, columns, cam, kind, world, rects, background,
                 t_open, t_close, key0, key1, permute_lens, permute_time, patterned_pixel,
                 patterned_lens, mj_columns, mj_rows, pattern_kind, pattern_base, pattern_groups, pattern_weights, out):
    """Mean value of each of ``count`` pixels' ``spp`` samples into ``out``, traced in
    blocks of about BLOCK_SAMPLES samples. ``source`` says where samples come from:
    drawn by numpy (``samples``), rebuilt from the uniforms of uniform or jittered
    groups, or from Owen-scrambled Sobol digits and seeds; unused inputs are
    placeholders. Times are as trace_pixels makes them: the time sample scaled to the
    shutter, else the opening time."""
    per_block = max(1, BLOCK_SAMPLES // spp)
    scratch = np.zeros((_ROWS, per_block * spp))
    timed = has_time or t_open != 0.0
    # one pixel's padding orders and time uniforms
    stream_lens, stream_time = np.zeros(spp, dtype=np.int64), np.zeros(spp, dtype=np.int64)
    stream_u = np.zeros(spp)
    # one pixel's multi-jittered pixel and lens patterns, and their permutations' work
    patterns = np.zeros((4, spp)) if patterned_pixel or patterned_lens else np.zeros((4, 1))
    ints = np.zeros((4, spp), dtype=np.int64) if patterned_pixel or patterned_lens else np.zeros((4, 1), dtype=np.int64)
    # one pixel's pmj02 points, as 53-bit integers
    points_u64 = np.zeros((spp, 2), dtype=np.uint64)
    # a pattern-per-group kind's work space (`_fill_arrays`): its draws, the orthogonal
    # arrays' level and offset permutations (Halton's digit permutations), its points
    arrays = source == SOURCE_ARRAY_STREAMS
    width, dims = spp, 2
    if arrays:
        dims = max(2, pattern_base.shape[1] // 2 if pattern_kind < 6 else
                   pattern_base.shape[0] if pattern_kind < 8 else 2)
        if pattern_kind == 7:                  # Halton's words: its permutations' and digits'
            for d in range(pattern_base.shape[0]):
                base, tail = pattern_base[d, 0], pattern_base[d, 1] - pattern_base[d, 2]
                width = max(width, pattern_base[d, 2] * base, (tail + 2) // 3)
    # one pixel's Philox words, computed in a loop of their own (which LLVM vectorises)
    words = np.zeros((4, width), dtype=np.uint64)
    array_draws = np.zeros((dims, width) if arrays else (1, 1), dtype=np.uint64)
    array_levels = np.zeros((dims, max(1, int(np.sqrt(spp)))) if arrays else (1, 1), dtype=np.int64)
    array_offsets = np.zeros((dims, width) if arrays else (1, 1), dtype=np.int64)
    # rows 0-4 a pixel's points in the kernel's columns, row 5 Halton's scaled digits
    array_points = np.zeros((6, width) if arrays else (1, 1))
    for first in range(0, count, per_block):
        block = min(per_block, count - first)
        if source == SOURCE_SAMPLES:
            _fill_samples(first, block, spp, scratch, samples, time_index, lens, has_time,
                          t_open, t_close)
        elif source == SOURCE_STRATA:
            _fill_strata(first, block, spp, scratch, uniforms_pixel, uniforms_lens, uniforms_time,
                         lens_order, time_order, jittered, cells, counts, scales, lens, has_time,
                         t_open, t_close)
        elif source == SOURCE_OWEN:
            _fill_owen(first, block, spp, scratch, digits, seeds, lens_order, time_order, lens,
                       has_time, t_open, t_close)
        elif source == SOURCE_OWEN_STREAMS:
            _fill_owen_streams(first, block, spp, scratch, pixels, key0, key1, digits, lens,
                               has_time, permute_lens, permute_time, stream_lens, stream_time,
                               stream_u, words, t_open, t_close)
        elif arrays:
            _fill_array_streams(first, block, spp, scratch, pixels, key0, key1, lens, has_time,
                                permute_lens, permute_time, stream_lens, stream_time, stream_u,
                                pattern_groups, pattern_kind, pattern_base, pattern_weights, words,
                                array_draws, array_levels, array_offsets, array_points, t_open,
                                t_close)
        else:
            _fill_streams(first, block, spp, scratch, pixels, key0, key1, jittered, cells, counts,
                          scales, lens, has_time, permute_lens, permute_time, stream_lens,
                          stream_time, stream_u, patterned_pixel, patterned_lens, mj_columns,
                          mj_rows, pattern_kind, pattern_base, patterns, ints, words, points_u64,
                          t_open, t_close)
        for q in range(block):
            col = float(pixels[first + q] % columns)
            row = float(pixels[first + q] // columns)
            for j in range(spp):
                scratch[11, q * spp + j] = col
                scratch[12, q * spp + j] = row
        _block_values(scratch, block * spp, cam, kind, world, rects, background, timed)
        _reduce_block(scratch, first, block, spp, out)


def _run(source, count, spp, pixels, columns, cam, kind, world, rects, background, t_open,
         t_close, lens, has_time, samples=None, time_index=-1, uniforms=(None, None, None),
         orders=(None, None), jittered=False, cells=None, counts=None, scales=None,
         digits=None, seeds=None, key=0, permute=(False, False), patterns=(False, False),
         factors=None, pattern_kind=0, pattern_base=None, pattern_groups=None,
         pattern_weights=None):
    """Call `_pixel_means` with placeholders for the inputs ``source`` does not use."""
    if not available():
        raise ImportError("engine='numba' needs numba (pip install numba)")
    no3, no2i = np.zeros((1, 1, 1)), np.zeros((1, 1), dtype=np.int64)
    no2, no1 = np.zeros((1, 1)), np.zeros(1)
    no2u = np.zeros((1, 1), dtype=np.uint64)
    needs_identity = source < SOURCE_STREAMS and any(o is None for o in orders)
    if not any(patterns):
        factors = (1, 1)
    elif factors is None:
        factors = balanced_factors(spp, 2)
    identity = np.tile(np.arange(spp), (count, 1)) if needs_identity else no2i
    out = np.empty(count)
    _pixel_means(source, count, spp, no3 if samples is None else np.ascontiguousarray(samples),
                 int(time_index), *(no3 if u is None else u for u in uniforms),
                 *(identity if o is None else o for o in orders), bool(jittered),
                 no2 if cells is None else cells, no1 if counts is None else counts,
                 no1 if scales is None else scales, no2u if digits is None else digits,
                 no2u if seeds is None else seeds, bool(lens), bool(has_time), pixels, columns,
                 cam, kind, world, rects, float(background), float(t_open), float(t_close),
                 np.uint64(key & 0xFFFFFFFF), np.uint64(key >> 32), bool(permute[0]),
                 bool(permute[1]), bool(patterns[0]), bool(patterns[1]), *factors, int(pattern_kind),
                 no2i if pattern_base is None else pattern_base,
                 no2i if pattern_groups is None else pattern_groups,
                 no2 if pattern_weights is None else pattern_weights, out)
    return out


def pixel_means(samples, pixels, columns, cam, kind, world, rects, background,
                t_open, t_close, time_index):
    """Pixel means of (P, spp, d) camera samples drawn by numpy."""
    count, spp = samples.shape[:2]
    return _run(SOURCE_SAMPLES, count, spp, pixels, columns, cam, kind, world, rects, background,
                t_open, t_close, lens=cam[8] != 0.0, has_time=time_index >= 0, samples=samples,
                time_index=time_index)


def pixel_means_strata(uniforms, orders, tables, pixels, columns, cam, kind, world, rects,
                       background, t_open, t_close):
    """Pixel means of groups rebuilt per sample from their uniforms (pixel, lens, time;
    None where unused), the lens and time padding orders (None: index order) and the
    cell tables of `_compiled.strata_tables`."""
    pixel_u, lens_u, time_u = uniforms
    jittered, cells, counts, scales = tables
    count, spp = pixel_u.shape[:2]
    return _run(SOURCE_STRATA, count, spp, pixels, columns, cam, kind, world, rects, background,
                t_open, t_close, lens=lens_u is not None, has_time=time_u is not None,
                uniforms=uniforms, orders=orders, jittered=jittered, cells=cells, counts=counts,
                scales=scales)


def pixel_means_owen(draws, pixels, columns, cam, kind, world, rects, background, t_open, t_close):
    """Pixel means of Owen-scrambled Sobol samples from their digits (spp, 5) and seeds
    (P, 5) in the five columns, with the lens and time orders."""
    digits, seeds, lens_order, time_order, lens, has_time = draws
    return _run(SOURCE_OWEN, seeds.shape[0], digits.shape[0], pixels, columns, cam, kind, world,
                rects, background, t_open, t_close, lens=lens, has_time=has_time,
                orders=(lens_order, time_order), digits=digits, seeds=seeds)


def pixel_means_streams(key, tables, permute, patterns, factors, lens, has_time, pixels, columns,
                        cam, kind, world, rects, background, t_open, t_close, spp, digits=None,
                        pattern_kind=0, pattern_base=None, pattern_groups=None,
                        pattern_weights=None):
    """Pixel means of uniform, jittered or multi-jittered groups drawn from the render's
    Philox streams (`raytrace.streams`) inside the kernel; ``permute`` (lens, time) says
    which groups padding reorders, ``patterns`` (pixel, lens) which are multi-jittered
    on the grid ``factors`` (None: `samplers.balanced_factors`), or, by ``pattern_kind``
    (`raytrace.streams`), Kensler's correlated multi-jittered or N-queens patterns
    (``pattern_base``: the N-queens base permutation); ``digits`` (spp, 5)
    make every group Owen-scrambled Sobol with seeds from the streams; ``pattern_groups``
    (G, 7) make them one pattern a group (`raytrace._fill_arrays`, ``pattern_kind`` 4-7:
    oa, oa-jittered, sobol, halton, with their tables ``pattern_base`` and
    ``pattern_weights``)."""
    jittered, cells, counts, scales = tables
    if pattern_groups is not None:
        return _run(SOURCE_ARRAY_STREAMS, len(pixels), spp, pixels, columns, cam, kind, world,
                    rects, background, t_open, t_close, lens=lens, has_time=has_time, key=key,
                    permute=permute, pattern_kind=pattern_kind, pattern_base=pattern_base,
                    pattern_groups=pattern_groups, pattern_weights=pattern_weights)
    if digits is not None:
        return _run(SOURCE_OWEN_STREAMS, len(pixels), spp, pixels, columns, cam, kind, world,
                    rects, background, t_open, t_close, lens=lens, has_time=has_time,
                    digits=digits, key=key, permute=permute)
    return _run(SOURCE_STREAMS, len(pixels), spp, pixels, columns, cam, kind, world, rects,
                background, t_open, t_close, lens=lens, has_time=has_time, jittered=jittered,
                cells=cells, counts=counts, scales=scales, key=key, permute=permute,
                patterns=patterns, factors=factors, pattern_kind=pattern_kind,
                pattern_base=pattern_base)
