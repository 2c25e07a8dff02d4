"""The compiled render (numba): pixels' means from their samplers' patterns, or from
samples drawn by numpy, traced block by block (`raytrace.engine.blocks`).

`pattern_means` is compiled once for every sampler: it calls each group's compiled
pattern (`samplers.kernels.pattern`) through its address, a block of pixels at a time,
so a sampler, a plugin's included, brings its own compiled pattern from its own disk
cache and nothing here is compiled again for it (`docs/architecture.md` measures the
compositions). Its records: the groups' layout, patterns' addresses and tables
(`kernel_groups`), the pixels, spp, the key, the scene (`scene_record`) and the output.
"""

from __future__ import annotations

import numpy as np

from samplers import check_points
from samplers.kernels import (PATTERN_SIGNATURE, available, bounded_word, drop_stale_caches, jit as _jit,
                              pattern_addresses, pattern_at, pixel_words)

from ..samples import camera_samples, sample_groups
from .blocks import BLOCK_SAMPLES, ROWS, block_values, reduce_block
from .params import camera_parameters, checkerboard_parameters, rectangle_parameters
from .plan import PURPOSE_PADDING, compiled_forms, draw_groups

# numba keys a kernel's cache by its own file alone; these compile in each other
drop_stale_caches(__file__, ("*.py", "../worlds.py"), "raytrace-engine")

# the scratch rows a pattern writes before padding reorders its points
_BUFFER = 13


@_jit(inline=True)
def _padding_order(order, start, draws, spp):
    """order[start:start + spp] the Fisher-Yates permutation whose step s takes the word
    draws[s] bounded to s + 1 (`samplers.fisher_yates`)."""
    for j in range(spp):
        order[start + j] = j
    for s in range(spp - 1, 0, -1):
        r = bounded_word(draws[s], s + 1)
        held = order[start + r]
        order[start + r] = order[start + s]
        order[start + s] = held


@_jit(inline=True)
def _first_outside(scratch, row0, dim, n):
    """Index d * n + k of the first value outside [0, 1) (NaN included) in rows row0 ..
    row0 + dim - 1, else -1: a pattern's points checked as written, one reduction a
    row (a plugin's compiled pattern is code we did not write)."""
    for d in range(dim):
        inside = True
        for k in range(n):
            v = scratch[row0 + d, k]
            inside = inside & (v >= 0.0) & (v < 1.0)
        if not inside:
            for k in range(n):
                v = scratch[row0 + d, k]
                if not (v >= 0.0 and v < 1.0):
                    return d * n + k
    return -1


@_jit(inline=True)
def _pixel_rows(scratch, pixels, first, block, spp, columns):
    """Each sample's pixel column and row into scratch rows 11 and 12."""
    for q in range(block):
        col = float(pixels[first + q] % columns)
        row = float(pixels[first + q] // columns)
        for j in range(spp):
            scratch[11, q * spp + j] = col
            scratch[12, q * spp + j] = row


@_jit(inline=True)
def _shutter(scratch, n, has_time, t_open, t_close):
    """Row 4 from the time samples to times: scaled to the shutter, else its opening."""
    for k in range(n):
        scratch[4, k] = t_open + scratch[4, k] * (t_close - t_open) if has_time else t_open


@_jit
def _pattern_means(layout, addresses, tables, pixels, spp, key, scene, out, fault):
    """Mean value of each pixel's ``spp`` samples into ``out``, traced in blocks of
    about BLOCK_SAMPLES samples, group g's points made by the compiled pattern at
    ``addresses[g]`` from its ``tables[g]`` (``layout[g]``: `kernel_groups`). A
    checked point outside [0, 1) stops the render with ``fault`` = (group, pixel,
    sample, coordinate, value)."""
    cam, world, rects, columns, kind, background, t_open, t_close, has_time = scene
    per_block = max(1, BLOCK_SAMPLES // spp)
    scratch = np.zeros((ROWS, per_block * spp))
    orders = np.zeros((3, per_block * spp), dtype=np.int64)
    words = np.zeros((4, spp), dtype=np.uint64)
    lens_padded, time_padded = _padded(layout)
    timed = has_time or t_open != 0.0
    for first in range(0, pixels.shape[0], per_block):
        block = min(per_block, pixels.shape[0] - first)
        if lens_padded or time_padded:
            _block_orders(pixels, first, block, spp, key, lens_padded, time_padded, words, orders)
        for g in range(layout.shape[0]):
            bad = _draw_group(layout[g], addresses[g], tables[g], pixels, first, block, spp, key,
                              scratch, orders)
            if bad >= 0:
                _record_fault(fault, g, bad, layout[g], pixels, first, block * spp, spp, scratch)
                return
        _shutter(scratch, block * spp, has_time, t_open, t_close)
        _pixel_rows(scratch, pixels, first, block, spp, columns)
        block_values(scratch, block * spp, cam, kind, world, rects, background, timed)
        reduce_block(scratch, first, block, spp, out)


@_jit(inline=True)
def _padded(layout):
    """Whether any group takes the lens padding permutation, and the time one."""
    lens, time = False, False
    for g in range(layout.shape[0]):
        lens = lens or layout[g, 2] == 1
        time = time or layout[g, 2] == 2
    return lens, time


@_jit(inline=True)
def _block_orders(pixels, first, block, spp, key, lens, time, words, orders):
    """The block's padding permutations from purpose 1: word 1 the lens one's draws,
    word 2 the time one's (rows 1 and 2 of ``orders``)."""
    for q in range(block):
        pixel_words(np.uint64(pixels[first + q]), PURPOSE_PADDING, 0, spp, key[0], key[1], words)
        if lens:
            _padding_order(orders[1], q * spp, words[1], spp)
        if time:
            _padding_order(orders[2], q * spp, words[2], spp)


@_jit(inline=True)
def _draw_group(layout, address, tables, pixels, first, block, spp, key, scratch, orders):
    """One group's points for the block into its sample rows: straight where they are
    consecutive rows in index order, else through the buffer rows and the group's
    padding permutation. Returns `_first_outside` of a checked group's points, else -1."""
    dim, purpose, order, checked, direct = layout[0], layout[1], layout[2], layout[3], layout[4]
    written = layout[5] if direct else _BUFFER
    n = block * spp
    ints, floats = tables
    pattern = pattern_at(address[0], address[1])
    pattern(pixels, first, block, spp, dim, purpose, key[0], key[1], ints, floats,
            scratch[written:written + dim])
    bad = _first_outside(scratch, written, dim, n) if checked else -1
    if bad >= 0 or direct:
        return bad
    for d in range(dim):
        row, source = layout[5 + d], _BUFFER + d
        for q in range(block):
            start = q * spp
            for j in range(spp):
                at = start + (orders[order, start + j] if order else j)
                scratch[row, start + j] = scratch[source, at]
    return -1


@_jit(inline=True)
def _record_fault(fault, g, bad, layout, pixels, first, n, spp, scratch):
    """fault = (group, pixel, sample, coordinate, value) of the point ``bad``."""
    d, k = bad // n, bad % n
    written = layout[5] if layout[4] else _BUFFER
    fault[0], fault[1], fault[2] = g, pixels[first + k // spp], k % spp
    fault[3], fault[4] = d, scratch[written + d, k]


@_jit
def _sample_means(samples, pixels, time_index, scene, out):
    """Pixel means of (P, spp, d) camera samples drawn by numpy."""
    cam, world, rects, columns, kind, background, t_open, t_close, has_time = scene
    count, spp = samples.shape[0], samples.shape[1]
    per_block = max(1, BLOCK_SAMPLES // spp)
    scratch = np.zeros((ROWS, per_block * spp))
    lens = cam[8] != 0.0
    timed = has_time or t_open != 0.0
    for first in range(0, count, per_block):
        block = min(per_block, count - first)
        for q in range(block):
            for j in range(spp):
                k = q * spp + j
                scratch[0, k] = samples[first + q, j, 0]
                scratch[1, k] = samples[first + q, j, 1]
                if lens:
                    scratch[2, k] = samples[first + q, j, 2]
                    scratch[3, k] = samples[first + q, j, 3]
                scratch[4, k] = samples[first + q, j, time_index] if has_time else 0.0
        _shutter(scratch, block * spp, has_time, t_open, t_close)
        _pixel_rows(scratch, pixels, first, block, spp, columns)
        block_values(scratch, block * spp, cam, kind, world, rects, background, timed)
        reduce_block(scratch, first, block, spp, out)


def kernels_loaded():
    """Whether this process has already compiled or loaded the kernels (so a compiled
    render costs no start-up)."""
    return available() and bool(_pattern_means.signatures or _sample_means.signatures)


def scene_record(scene, camera, world):
    """The scene as the kernels read it: (camera, checkerboard, rectangles, columns,
    world kind (0 checkerboard, 1 rectangles), background, shutter open and close,
    whether a time group is drawn)."""
    if world.kind == "checkerboard":
        kind, params, rects = 0, checkerboard_parameters(world), np.zeros((0, 16))
    else:
        kind, params, rects = 1, np.zeros(17), rectangle_parameters(world)
    t_open, t_close = scene.camera.shutter
    has_time = sample_groups(scene)[-1] == 1
    return (camera_parameters(camera), params, np.ascontiguousarray(rects), int(camera.columns),
            kind, float(world.background), float(t_open), float(t_close), bool(has_time))


def kernel_groups(plan):
    """The plan's groups as `_pattern_means` reads them: layout (G, 10) int64 rows of
    dim, purpose, padding order (0 none, 1 the lens one, 2 the time one), whether its
    points are checked, whether they go straight to their rows (consecutive rows, no
    padding), then the sample rows (-1 past dim); the compiled patterns' addresses (G,
    2); their tables, a tuple of (ints, floats). Every pattern but samplab's own (tested
    here) is checked: the check costs ~0.2 ns a ray, 5 % of a uniform render."""
    layout = np.full((len(plan.groups), 10), -1, dtype=np.int64)
    addresses = np.empty((len(plan.groups), 2), dtype=np.int64)
    for g, group in enumerate(plan.groups):
        compiled = group.pattern.compiled()
        if getattr(compiled, "signatures", None) is None or PATTERN_SIGNATURE.args not in compiled.signatures:
            raise TypeError(f"the compiled pattern {compiled!r} was not compiled for the pattern "
                            f"signature: decorate it with samplers.kernels.pattern")
        own = (compiled.py_func.__module__ or "").startswith(("samplers.kernels.", "samplers.families."))
        direct = group.order == 0 and group.rows == tuple(range(group.rows[0], group.rows[0] + group.dim))
        layout[g, :5] = group.dim, group.purpose, group.order, not own, direct
        layout[g, 5:5 + group.dim] = group.rows
        addresses[g] = pattern_addresses(compiled)
    return layout, addresses, tuple(group.tables for group in plan.groups)


def kernel_tracer(scene, camera, world, sampler, spp, strategy, screen_seed=None, plan=None,
                  key=0):
    """A function (pixels, generator) -> pixel means through the compiled kernels; with
    a `raytrace.engine.plan.Plan`, (pixels, None) -> pixel means drawn from the
    streams of ``key``."""
    if not available():
        raise ImportError("engine='numba' needs numba (pip install numba)")
    record = scene_record(scene, camera, world)
    if plan is not None:
        layout, addresses, tables = kernel_groups(plan)
        words = (np.uint64(key & 0xFFFFFFFF), np.uint64(key >> 32))

        def trace(pixels, gen=None):
            out, fault = np.empty(len(pixels)), np.full(5, -1.0)
            _pattern_means(layout, addresses, tables, np.ascontiguousarray(pixels, dtype=np.int64),
                           spp, words, record, out, fault)
            if fault[0] >= 0:
                g, pixel, sample, coordinate = (int(v) for v in fault[:4])
                raise ValueError(
                    f"the compiled pattern of sampler {sampler.where} wrote {float(fault[4])!r} at pixel "
                    f"{pixel}, sample {sample}, coordinate {coordinate} of its "
                    f"{plan.groups[g].dim}-dimensional group; a pattern must write floats in [0, 1)")
            return out
        return trace
    groups = sample_groups(scene)
    time_index = sum(groups) - 1

    def means(samples, pixels):
        out = np.empty(len(pixels))
        _sample_means(np.ascontiguousarray(samples), np.ascontiguousarray(pixels, dtype=np.int64),
                      time_index, record, out)
        return out

    forms = compiled_forms(sampler, strategy, groups)
    dim = sum(groups)

    def built(points, count, width):
        return check_points(points, (count, spp, width),
                            f"the compiled form of sampler {sampler.where} built")
    if forms is not None and forms[0].layout == "screen":
        # the image's draws once, from its one seed, as every numpy chunk draws them
        form = forms[0]
        draws = form.draw(np.random.default_rng(screen_seed), None, spp, dim)
        resolution = (camera.columns, camera.rows)

        def trace(pixels, gen=None):
            where = np.stack([pixels % camera.columns, pixels // camera.columns], axis=1)
            return means(built(form.build(draws, spp, dim, len(pixels), where, resolution),
                               len(pixels), dim), pixels)
        return trace
    if forms is None:
        def trace(pixels, gen):
            return means(camera_samples(scene, sampler, spp, strategy, gen, len(pixels), pixels,
                                        screen_seed), pixels)
        return trace
    if strategy == "joint":
        def trace(pixels, gen):
            return means(built(forms[0].points(gen, len(pixels), spp, dim), len(pixels), dim),
                         pixels)
        return trace
    def trace(pixels, gen):
        # each group built by its form from its own draws, paired by its padding order
        samples = np.empty((len(pixels), spp, dim))
        rows = np.arange(len(pixels))[:, None]
        offset = 0
        drawn = draw_groups(groups, forms, spp, strategy, gen, len(pixels))
        for width, form, (draws, order) in zip(groups, forms, drawn):
            points = built(form.build(draws, spp, width), len(pixels), width)
            samples[..., offset:offset + width] = points if order is None else points[rows, order]
            offset += width
        return means(samples, pixels)
    return trace
