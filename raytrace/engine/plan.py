"""What a render draws: the scene's groups of dimensions, each from its sampler's
pattern on the render's streams, or from a generator per tile.

Every random number of a render is a Philox4x32-10 word (`samplers.philox4x32`) of a
counter (sample, flat pixel index, purpose, extra) under the render's 64-bit key,
which `render` draws once from its ``rng``, so a pixel's samples depend on nothing but
the key and the pixel: not on the chunk it falls in, the thread that traces it, the
engine, or the window rendered (`render(region=)`).

A scene uses up to three groups of dimensions (`raytrace.samples.sample_groups`): the
pixel (2), the lens (2) and the time (1). A sampler whose `samplers.CompiledForm` has a
`samplers.StreamPattern` makes each group's points from the counters of the group's
purpose (2 the pixel, 3 the lens, 4 the time; 2 for strategy 'joint', one pattern over
every dimension); how it uses the samples' and the extra words is the sampler's own
(its pattern's docstring says). The engine owns purpose 1: words 1 and 2 of sample i
are the Fisher-Yates draws at step i of the lens and of the time padding permutation
(strategy 'shuffled', for samplers whose groups padding reorders), so sample j takes
the point ``order[j]`` of the lens and time groups. Points of a sampler that padding
does not reorder (``permuted=False``: independent uniform points) are drawn as one
group over consecutive groups, which is the same distribution with fewer words.

Any other sampler draws from a numpy Generator per tile of `tile_pixels(spp)` pixels
(`tile_generator`: the SeedSequence child (key, tile)): a stream per tile, fixed by the
key and the tile's index alone, so those renders are local too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from samplers import (StreamPattern, check_points, fisher_yates, group_samplers, padding_draws,
                      stream_words)

#: the engine's purpose: the padding permutations' draws (words 1: lens, 2: time)
PURPOSE_PADDING = 1
#: each group's purpose (strategy 'joint': the pixel's, for one pattern of every dimension)
PURPOSES = {"pixel": 2, "lens": 3, "time": 4}
#: the kernel's sample rows each group fills: pixel x, y, lens u, v, time
ROWS = {"pixel": (0, 1), "lens": (2, 3), "time": (4,)}
#: which padding permutation reorders a group (0: none; the word of purpose 1 it takes)
ORDERS = {"pixel": 0, "lens": 1, "time": 2}
#: the largest tile of the numpy-drawn samplers, in pixels (consecutive flat indices)
TILE_MAX = 4096
# rays a tile holds at most (beyond one pixel's spp): a render's chunk, so a numpy
# sampler is called as often as before tiles (each call costs tens of microseconds)
TILE_RAYS = 1 << 16


@dataclass(frozen=True)
class Group:
    """One pattern a pixel: ``dim`` dimensions of ``pattern`` from the counters of
    ``purpose``, written to the kernel's sample ``rows``, sample j taking point
    ``order[j]`` of the padding permutation ``order`` (0: point j)."""
    pattern: StreamPattern
    dim: int
    purpose: int
    rows: tuple
    order: int
    tables: tuple            # (ints, floats): the pattern's tables for (spp, dim)


@dataclass(frozen=True)
class Plan:
    """The groups a render draws from its streams, and the kernel rows the scene uses
    in the order of its samples' columns."""
    groups: tuple
    columns: tuple


def group_names(groups):
    """Names of the scene's sample groups: ('pixel', 'lens', 'time') as used."""
    has_lens = len(groups) > 1 and groups[1] == 2
    return ("pixel", "lens" if has_lens else "time", "time")[:len(groups)]


def compiled_forms(sampler, strategy, groups):
    """The `CompiledForm` of each group (one for 'joint'), or None when a group's
    sampler (a `samplers.SamplerInfo`) has none and numpy must draw the samples."""
    if strategy == "joint":
        if not sampler.takes_dim(sum(groups)):
            return None                 # numpy's sampler call gives the error
        entries = [sampler]
    else:
        entries = group_samplers(sampler, groups)
    forms = tuple(entry.compiled for entry in entries)
    return None if any(form is None for form in forms) else forms


def stream_plan(sampler, strategy, groups, spp):
    """The `Plan` of a render whose every group's form has a `samplers.StreamPattern`
    that serves (spp, its dimensions), else None: a generator per tile draws it."""
    forms = compiled_forms(sampler, strategy, groups)
    if forms is None or any(form.pattern is None for form in forms):
        return None
    names = group_names(groups)
    columns = tuple(row for name in names for row in ROWS[name])
    if strategy == "joint":
        parts = [(forms[0], sum(groups), PURPOSES["pixel"], columns, 0)]
    else:
        shuffled = strategy == "shuffled"
        parts = [(form, dim, PURPOSES[name], ROWS[name],
                  ORDERS[name] if shuffled and form.permuted else 0)
                 for name, form, dim in zip(names, forms, groups)]
        parts = _merged(parts)
    made = []
    for form, dim, purpose, rows, order in parts:
        tables = form.pattern.tables_for(spp, dim)
        if tables is None:
            return None
        made.append(Group(form.pattern, dim, purpose, rows, order, tables))
    return Plan(tuple(made), columns)


def _merged(parts):
    """Consecutive groups of one form that padding does not reorder (independent
    uniform points) as one group of all their dimensions."""
    merged = [parts[0]]
    for part in parts[1:]:
        form, dim, _, rows, order = part
        last = merged[-1]
        if form is last[0] and not form.permuted and order == 0 and last[4] == 0:
            merged[-1] = (form, last[1] + dim, last[2], last[3] + rows, 0)
        else:
            merged.append(part)
    return merged


def padding_orders(key, pixels, spp, plan):
    """{order: (P, spp) permutations} of the padding permutations ``plan`` uses."""
    wanted = {group.order for group in plan.groups if group.order}
    if not wanted:
        return {}
    words = stream_words(key, pixels, spp, PURPOSE_PADDING)
    return {order: fisher_yates(words[order]) for order in wanted}


def stream_samples(key, pixels, spp, plan, where="a sampler"):
    """(P, spp, d) camera samples of the flat pixel indices ``pixels`` from the render's
    streams, the columns those of `plan.columns` (the numpy engine's draw, number for
    number the compiled kernel's); each pattern's points checked (`samplers.check_points`),
    ``where`` naming the sampler."""
    out = np.empty((len(pixels), spp, len(plan.columns)))
    orders = padding_orders(key, pixels, spp, plan)
    starts = (np.arange(len(pixels)) * spp)[:, None]
    for group in plan.groups:
        points = check_points(group.pattern.numpy(key, pixels, spp, group.dim, group.purpose,
                                                  group.tables),
                              (len(pixels), spp, group.dim), f"the numpy pattern of {where} made")
        if group.order:
            # whole points by flat index: 8x the speed of points[rows, order] (4096 x 16)
            index = (orders[group.order] + starts).reshape(-1)
            points = np.take(points.reshape(-1, group.dim), index, axis=0).reshape(points.shape)
        for d, row in enumerate(group.rows):
            out[..., plan.columns.index(row)] = points[..., d]
    return out


def render_key(gen):
    """The render's 64-bit Philox key, drawn once from the Generator ``gen``."""
    return int(gen.integers(0, 2 ** 64, dtype=np.uint64))


def tile_pixels(spp):
    """Pixels per tile for numpy-drawn samplers: a power of two, at most TILE_MAX,
    ``TILE_RAYS // spp`` or fewer (one pixel at least). A function of spp alone, so a
    pixel's tile does not depend on chunking, workers or the window rendered."""
    fit = max(1, min(TILE_MAX, TILE_RAYS // spp))
    return 1 << (fit.bit_length() - 1)


def tile_generator(key, tile):
    """The numpy Generator of tile number ``tile`` of the render keyed ``key``: PCG64
    from the SeedSequence (key, spawn key (tile,)), as ``SeedSequence(key).spawn``
    makes its children (numpy's Philox would do, at half PCG64's speed in the draws)."""
    return np.random.default_rng(np.random.SeedSequence(key, spawn_key=(int(tile),)))


def draw_groups(groups, forms, spp, strategy, gen, count):
    """Each group's draws and its padding order (None: not permuted), in the order in
    which `samplers.stratified_groups` calls the generator (`samplers.padding_draws`)."""
    draws = [lambda gen, count, n, dim, form=form: form.draw(gen, count, n, dim) for form in forms]
    permuted = [form.permuted for form in forms]
    return [(part, order) for _, part, order in
            padding_draws(gen, count, spp, groups, draws, permuted, strategy, compiled=True)]
