"""Tracing a block of camera samples (numba): the thin-lens rays, the analytic worlds'
values and each pixel's mean, from the samples in the scratch rows 0-4.

The numpy path in `camera.ThinLensCamera.camera_rays` and `worlds.shade_*` is the
reference implementation. These routines repeat its arithmetic operation for
operation (same order; no fast-math, so no fused multiply-adds), with two exceptions
that change no result beyond the last bit: the concentric map's sin and cos are
fdlibm's polynomials (within one ulp of libm) and a division by a power of two is the
exact multiplication by its reciprocal. Samples go through in blocks of about 1024,
held in one scratch array, so that LLVM vectorises the camera and shading loops.

Scratch rows: 0-4 the samples (pixel x, y, lens u, v, time), 5-8 the rays (ox, oy,
dir_x, dir_y), 9 the values, 10 the nearest hit, 11 and 12 the pixel's column and row,
13-17 a pattern's points before padding reorders them.
"""

from __future__ import annotations

import math

import numpy as np

from samplers.kernels import jit as _jit

from ..worlds import DEPTH_TIE

_KEEP = 1.0 - DEPTH_TIE          # worlds.shade_rectangles' tie rule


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
def camera_block(s0, s1, s2, s3, n, col, row, cam, ox, oy, dir_x, dir_y):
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
        _square_lens(s2, s3, n, radius, ox, oy)
    elif aperture == 2.0:
        _concentric_lens(s2, s3, n, radius, ox, oy)
    elif aperture == 3.0:
        _polar_lens(s2, s3, n, radius, ox, oy)
    if aperture != 0.0 and finite_focus == 1.0:
        for j in range(n):
            dir_x[j] = dir_x[j] - ox[j]
            dir_y[j] = dir_y[j] - oy[j]
    return -d1 * scale


@_jit(inline=True)
def _square_lens(s2, s3, n, radius, ox, oy):
    """Lens points on the square aperture."""
    for j in range(n):
        ox[j] = s2[j] * (2.0 * radius) - radius
        oy[j] = s3[j] * (2.0 * radius) - radius


@_jit(inline=True)
def _concentric_lens(s2, s3, n, radius, ox, oy):
    """Lens points by `samplers._disk.concentric_map`: phi = pi/4 (b/a) on the wide
    wedges and pi/2 - pi/4 (a/b) on the tall ones, where cos and sin swap roles."""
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


@_jit(inline=True)
def _polar_lens(s2, s3, n, radius, ox, oy):
    """Lens points by the polar map (r = sqrt(u), phi = 2 pi v)."""
    for j in range(n):
        r = math.sqrt(s2[j])
        phi = 2.0 * math.pi * s3[j]
        ox[j] = r * math.cos(phi) * radius
        oy[j] = r * math.sin(phi) * radius


@_jit
def checker_block(ox, oy, dir_x, dir_y, dz, n, world, background, values):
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


ROWS = 18
# Samples traced per block: long enough for vector loops to pay, short enough that the
# scratch rows (13 x 1024 doubles) stay in the L1/L2 cache.
BLOCK_SAMPLES = 1024


@_jit(inline=True)
def block_values(scratch, n, cam, kind, world, rects, background, timed):
    """Trace the n samples in the scratch rows; their values end up in row 9."""
    dz = camera_block(scratch[0], scratch[1], scratch[2], scratch[3], n, scratch[11],
                       scratch[12], cam, scratch[5], scratch[6], scratch[7], scratch[8])
    if kind == 0:
        checker_block(scratch[5], scratch[6], scratch[7], scratch[8], dz, n, world,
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
def reduce_block(scratch, first, count, spp, out):
    """Means of ``count`` pixels' consecutive spp values into out[first:first + count]."""
    values = scratch[9]
    for q in range(count):
        out[first + q] = pairwise_sum(values, q * spp, spp) / spp
