"""The renderer's compiled path: which engine, and what the kernels are fed.

A sampler whose form the render's counter-based streams can make (`stream_plan`:
uniform, jittered, grid4d, nrooks, multijitter, cmj, nqueens, pmj02, sobol-owen, and, one
pattern a group or one joint pattern, oa, oa-jittered, sobol and halton) is drawn inside
the kernel from the render's key (`raytrace.streams`). Any other sampler registered with a
`samplers.CompiledForm` (a plugin's) is asked, tile by tile, for its draws (the very
numbers its numpy function would take from the generator, in the same order, group
by group as `samplers.stratified_groups` pads them) and the kernels trace what its own
``build`` makes of them, checked once a tile (`samplers.check_points`): only a form
whose draws are independent uniforms by its own word (``uniform_draws``: uniform,
jittered, grid4d, sobol-owen) is streamed or rebuilt per sample by its layout's rule.
Both engines thus see identical samples. A sampler without a form (poisson, a bare
callable) is drawn by numpy (`samples.camera_samples`) and only traced by the kernel.
Nothing here knows a sampler by name."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from samplers import check_points, nqueens_base, oa_runs, padding_draws, pmj02_xors, sobol_directions

from .samples import camera_samples, group_samplers, sample_groups
from .streams import halton_tables

ENGINES = ("auto", "numpy", "numba")
# 'auto' in a process that has not loaded the kernels stays on numpy below this many
# rays, counted over the process's renders (`choose_engine`): importing numba and
# loading the cached kernels costs ~0.6 s, and since the numpy engine computes Philox
# in numpy it traces ~250 ns a ray (2 threads) against the kernels' ~17 ns. Switching
# once numpy has spent what the load costs (the ski-rental rule: never more than twice
# the better choice in hindsight) puts the switch near 2.4 M rays, 2^21. Measured
# (benchmarks/render.py, AMD EPYC, 2 cores, fresh processes, rect-lens): 2^21 rays
# numpy 0.69 s against numba 0.97 s, 2^22 1.44 against 1.11; a loop of 40 default
# 256 x 256 x 16-spp renders (benchmarks/default_loop.py) took 3.26 s with the switch
# at 2^23. Again after the numpy Philox went into blocks (2026-12-22, a slower day):
# numpy ~240 ns a ray, the load 0.8-0.9 s (0.28 s of it numba importing scipy.linalg),
# the ski-rental point 2^21.7. Once loaded, the kernels are 2-15x faster from 4096 rays
# on, and 'auto' uses them for every analytic render.
NUMBA_MIN_RAYS = 1 << 21
# columns of the kernels' five sample rows used by each group: pixel, lens, time
_COLUMNS = {"pixel": (0, 1), "lens": (2, 3), "time": (4,)}


# rays this process has rendered with engine='auto' on numpy, analytic worlds only: once
# they and the next render's pass NUMBA_MIN_RAYS, loading the kernels has paid for itself
_numpy_rays = [0]


def choose_engine(engine, world, rays):
    """'numpy' or 'numba' for a render of ``rays`` rays of ``world`` (camera space).

    'auto' counts the rays this process has already traced on numpy: a loop of small
    renders moves to the compiled kernels once their sum (not one render's) reaches
    NUMBA_MIN_RAYS, as one large render does."""
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if world.kind == "mesh":
        if engine == "numba":
            raise ValueError("engine='numba' traces the analytic worlds only; a mesh world uses numpy")
        return "numpy"
    if engine == "auto":
        if _numpy_rays[0] + rays < NUMBA_MIN_RAYS and not kernels_loaded():
            _numpy_rays[0] += rays
            return "numpy"
        from . import _kernels
        return "numba" if _kernels.available() else "numpy"
    return engine


def kernels_loaded():
    """Whether this process has already compiled or loaded the pixel kernels (so a
    compiled render costs no start-up)."""
    import sys

    kernels = sys.modules.get("raytrace._kernels")
    return kernels is not None and kernels.available() and bool(kernels._pixel_means.signatures)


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


def draw_groups(groups, forms, spp, strategy, gen, count):
    """Each group's draws and its padding order (None: not permuted), in the order in
    which `samplers.stratified_groups` calls the generator (`samplers.padding_draws`)."""
    draws = [lambda gen, count, n, dim, form=form: form.draw(gen, count, n, dim) for form in forms]
    permuted = [form.permuted for form in forms]
    return [(part, order) for _, part, order in
            padding_draws(gen, count, spp, groups, draws, permuted, strategy, compiled=True)]


def _owen_columns(groups, parts, spp, count):
    """Digits (spp, 5) and seeds (count, 5) for the kernel's five columns, from the
    (digits, seeds) of each group (or of one joint draw over all groups)."""
    digits = np.zeros((spp, 5), dtype=np.uint64)
    seeds = np.zeros((count, 5), dtype=np.uint64)
    names = group_names(groups)
    if len(parts) == 1 and len(groups) > 1:           # joint: one draw over every dimension
        part_digits, part_seeds = parts[0]
        parts, offset = [], 0
        for dim in groups:
            parts.append((part_digits[:, offset:offset + dim], part_seeds[:, offset:offset + dim]))
            offset += dim
    for name, (part_digits, part_seeds) in zip(names, parts):
        for c, column in enumerate(_COLUMNS[name]):
            digits[:, column] = part_digits[:, c]
            seeds[:, column] = part_seeds[:, c]
    return digits, seeds


# the pattern streams' kinds (raytrace.streams.MULTIJITTER .. SHIFTED)
KINDS = {"multijitter": 0, "nrooks": 0, "cmj": 1, "nqueens": 2, "pmj02": 3, "oa": 4,
         "oa-jittered": 5, "sobol": 6, "halton": 7, "shifted": 8}
# the kinds drawn as one pattern per group, in any dimension count (raytrace.streams.ARRAYS)
_ARRAYS = ("oa", "oa-jittered", "sobol", "halton", "shifted")
# an array kind's purpose per group (strategy 'joint': one pattern, purpose 2)
_OA_PURPOSES = {"pixel": 2, "lens": 3, "time": 4}


@dataclass(frozen=True)
class StreamPlan:
    """How a render draws a stream-capable sampler (`raytrace.streams`): the kernel's
    strata tables, the columns the scene uses, which groups padding permutes, and which
    are multi-jittered patterns."""
    tables: tuple
    columns: tuple
    permute: tuple          # (lens, time)
    lens: bool
    time: bool
    patterns: tuple = (False, False)        # (pixel, lens) multi-jittered
    factors: tuple | None = None            # their m x q grid (None: balanced_factors)
    digits: np.ndarray | None = None        # (spp, 5) Sobol digits: every group Owen-scrambled
    kind: int = 0                           # streams.MULTIJITTER .. SHIFTED (KINDS)
    base: np.ndarray | None = None          # NQUEENS' base (1, n); PMJ02's XOR offsets (2, 32);
                                            # OA's Bose array beside its ranks (n, 2 dim);
                                            # SOBOL's direction numbers (dim, bits);
                                            # HALTON's base, positions, explicit (dim, 3);
                                            # SHIFTED's groups' tables side by side
    groups: tuple = ()                      # ARRAYS: (purpose, kernel columns) of each
    weights: np.ndarray | None = None       # HALTON's digit weights (dim, 53)

    def group_table(self):
        """`groups` as the kernel reads them: (G, 7) int64 rows of purpose, dim and the
        kernel column of each dimension (-1 past dim)."""
        table = np.full((len(self.groups), 7), -1, dtype=np.int64)
        for row, (purpose, columns) in zip(table, self.groups):
            row[:2] = purpose, len(columns)
            row[2:2 + len(columns)] = columns
        return table


def _streamed(form):
    # a plugin's 'strata' or 'digits' form is drawn from its own draws: putting Philox
    # uniforms in their place rendered the built-in jittered (or sobol-owen) instead
    return form.stream is not None or _per_sample(form, ("strata", "digits"))


def _per_sample(form, layouts):
    # a layout's rule may stand for build only in a form that vouches for its draws
    return form.layout in layouts and form.uniform_draws


def _digits_plan(forms, strategy, groups, spp, columns, has_lens, has_time):
    """The plan of a 'digits' sampler (sobol-owen): its fixed digits (the draws' first
    part, which no generator changes) in the kernel's columns, seeds from the streams."""
    def digits_of(seed):               # only the seeds, discarded, come from the generator
        scratch = np.random.default_rng(seed)
        if strategy == "joint":
            parts = [forms[0].draw(scratch, 1, spp, sum(groups))]
        else:
            parts = [form.draw(scratch, 1, spp, dim) for form, dim in zip(forms, groups)]
        return _owen_columns(groups, parts, spp, 1)[0]

    digits = digits_of(0)
    if not np.array_equal(digits, digits_of(1)):
        return None                   # digits that a generator changes: it draws them
    shuffled = strategy == "shuffled"
    permute = (has_lens and shuffled and forms[1].permuted,
               has_time and shuffled and forms[-1].permuted)
    return StreamPlan(strata_tables({}, spp), columns, permute, has_lens, has_time,
                      digits=digits)


def _patterned(form, dim):
    return form.stream is not None and dim == 2


def _nrooks_1d(spp, dim):
    return (spp,) if dim == 1 else None


def _array_plan(forms, strategy, spp, columns, names, has_lens, has_time):
    """The plan of a sampler drawn as one pattern per group (oa, oa-jittered, sobol,
    halton, the shifted tables of lattice and kronecker), or None where numpy must draw
    (and refuse) it: a joint orthogonal array wider than the s + 1 columns Bose's has."""
    from math import isqrt

    if strategy == "joint":
        arrays = ((2, columns),)
        permute = (False, False)
    else:
        arrays = tuple((_OA_PURPOSES[name], _COLUMNS[name]) for name in names)
        shuffled = strategy == "shuffled"
        permute = (has_lens and shuffled and forms[1].permuted,
                   has_time and shuffled and forms[-1].permuted)
    widest = max(len(c) for _, c in arrays)
    kind = KINDS[forms[0].stream]
    weights = None
    if forms[0].stream in ("oa", "oa-jittered"):
        s = isqrt(spp)
        if s * s != spp or (spp > 1 and widest > s + 1):
            return None
        array, rank = oa_runs(s, widest) if spp > 1 else (np.zeros((1, widest), np.int64),) * 2
        base = np.concatenate([array, rank], axis=1)
    elif forms[0].stream == "sobol":
        base = sobol_directions(widest, max((spp - 1).bit_length(), 1))
    elif forms[0].stream == "shifted":
        # each group's own table (a lattice's depends on its dimension count), side by side
        base = np.concatenate([form.table(spp, len(c)) for form, (_, c) in
                               zip(forms if strategy != "joint" else forms[:1], arrays)], axis=1)
    else:
        base, weights = halton_tables(widest, spp)
    return StreamPlan(strata_tables({}, spp), columns, permute, has_lens, has_time, kind=kind,
                      base=np.ascontiguousarray(base, dtype=np.int64), groups=arrays,
                      weights=weights)


def stream_plan(sampler, strategy, groups, spp):
    """The `StreamPlan` of a render whose every group's form is drawn from streams
    ('strata' layouts: uniform, jittered; 'digits': sobol-owen; the 'multijitter' and
    'nrooks' streams), else None: a generator per tile draws it."""
    forms = compiled_forms(sampler, strategy, groups)
    if forms is None or not all(_streamed(form) for form in forms):
        return None
    names = group_names(groups)
    columns = tuple(c for name in names for c in _COLUMNS[name])
    has_lens, has_time = "lens" in names, names[-1] == "time"
    layouts = {form.layout == "digits" for form in forms}
    arrays = {form.stream in _ARRAYS for form in forms}
    if arrays == {True} and len({form.stream for form in forms}) == 1:
        return _array_plan(forms, strategy, spp, columns, names, has_lens, has_time)
    if True in arrays:
        return None                   # an array mixed with other groups: a generator draws
    if layouts == {True}:
        return _digits_plan(forms, strategy, groups, spp, columns, has_lens, has_time)
    if True in layouts:
        return None                   # digits mixed with other groups: a generator draws
    factors = (spp, 1) if any(form.stream == "nrooks" for form in forms) else None
    kind = next((KINDS[form.stream] for form in forms if form.stream in KINDS), 0)
    # the pattern's fixed integers: N-queens' base permutation, pmj02's XOR offsets
    base = (nqueens_base(spp)[0].astype(np.int64)[None, :] if kind == 2 else
            pmj02_xors() if kind == 3 else None)
    if strategy == "joint":
        form = forms[0]
        if form.stream is not None:
            if sum(groups) != 2:
                return None           # a pattern stream is 2D; numpy draws the rest
            return StreamPlan(strata_tables({}, spp), columns, (False, False), False, False,
                              (True, False), factors, kind=kind, base=base)
        grid = form.grid(spp, sum(groups)) if form.grid is not None else None
        cells, counts = np.zeros((5, spp)), np.ones(5)
        if grid is not None:
            for column, cell, size in zip(columns, np.unravel_index(np.arange(spp), grid), grid):
                cells[column], counts[column] = cell, size
        scales = np.array([1.0 / c if (int(c) & (int(c) - 1)) == 0 else 0.0 for c in counts])
        return StreamPlan((grid is not None, cells, counts, scales), columns, (False, False),
                          has_lens, has_time)
    if any(form.stream is not None and dim not in (1, 2) for form, dim in zip(forms, groups)):
        return None
    # a 1D group of a pattern stream: N-rooks' is one point per 1/n (multijitter's 1D
    # groups are drawn as jittered, `samples.group_samplers`)
    grids = {name: (form.grid(spp, dim) if form.layout == "strata" and form.grid is not None
                    else _nrooks_1d(spp, dim) if form.stream == "nrooks" else None)
             for name, form, dim in zip(names, forms, groups)}
    shuffled = strategy == "shuffled"
    permute = (has_lens and shuffled and forms[1].permuted,
               has_time and shuffled and forms[-1].permuted)
    patterns = (_patterned(forms[0], groups[0]), has_lens and _patterned(forms[1], groups[1]))
    return StreamPlan(strata_tables(grids, spp), columns, permute, has_lens, has_time, patterns,
                      factors, kind=kind, base=base)


def kernel_tracer(scene, camera, world, sampler, spp, strategy, screen_seed=None, plan=None,
                  key=0):
    """A function (pixels, generator) -> pixel means through the compiled kernels; with
    a `StreamPlan`, (pixels, None) -> pixel means drawn from the streams of ``key``."""
    from . import _kernels

    cam = _kernels.camera_parameters(camera)
    if world.kind == "checkerboard":
        kind, params, rects = 0, _kernels.checkerboard_parameters(world), np.zeros((0, 16))
    else:
        kind, params, rects = 1, np.zeros(16), _kernels.rectangle_parameters(world)
    groups = sample_groups(scene)
    time_index = sum(groups) - 1 if groups[-1] == 1 else -1
    t_open, t_close = scene.camera.shutter
    scene_args = (camera.columns, cam, kind, params, rects, world.background, t_open, t_close)
    if plan is not None:
        table = plan.group_table() if plan.groups else None

        def trace(pixels, gen=None):
            return _kernels.pixel_means_streams(key, plan.tables, plan.permute, plan.patterns,
                                                plan.factors, plan.lens, plan.time, pixels,
                                                *scene_args, spp, plan.digits, plan.kind,
                                                plan.base, table, plan.weights)
        return trace
    forms = compiled_forms(sampler, strategy, groups)

    def built(points, count, dim):
        return check_points(points, (count, spp, dim),
                            f"the compiled form of sampler {sampler.where} built")
    if forms is not None and forms[0].layout == "screen":
        # the image's draws once, from its one seed, as every numpy chunk draws them
        dim, form = sum(groups), forms[0]
        draws = form.draw(np.random.default_rng(screen_seed), None, spp, dim)
        resolution = (camera.columns, camera.rows)

        def trace(pixels, gen=None):
            where = np.stack([pixels % camera.columns, pixels // camera.columns], axis=1)
            samples = built(form.build(draws, spp, dim, len(pixels), where, resolution),
                            len(pixels), dim)
            return _kernels.pixel_means(samples, pixels, *scene_args, time_index)
        return trace
    if forms is None:
        def trace(pixels, gen):
            samples = camera_samples(scene, sampler, spp, strategy, gen, len(pixels), pixels,
                                     screen_seed)
            return _kernels.pixel_means(samples, pixels, *scene_args, time_index)
        return trace
    names = group_names(groups)
    has_lens, has_time = "lens" in names, names[-1] == "time"
    if all(_per_sample(form, ("digits",)) for form in forms):
        def trace(pixels, gen):
            if strategy == "joint":
                drawn = [(forms[0].draw(gen, len(pixels), spp, sum(groups)), None)]
            else:
                drawn = draw_groups(groups, forms, spp, strategy, gen, len(pixels))
            digits, seeds = _owen_columns(groups, [d for d, _ in drawn], spp, len(pixels))
            orders = dict(zip(names, (order for _, order in drawn)))
            return _kernels.pixel_means_owen((digits, seeds, orders.get("lens"), orders.get("time"),
                                              has_lens, has_time), pixels, *scene_args)
        return trace
    if strategy == "joint":
        def trace(pixels, gen):
            samples = built(forms[0].points(gen, len(pixels), spp, sum(groups)), len(pixels),
                            sum(groups))
            return _kernels.pixel_means(samples, pixels, *scene_args, time_index)
        return trace
    # the built-in 'strata' groups are rebuilt per sample from their uniforms; any other
    # group is built by its form and traced as plain coordinates (a grid of one cell)
    per_sample = [_per_sample(form, ("strata",)) for form in forms]
    grids = [form.grid(spp, dim) if rule and form.grid is not None else None
             for form, dim, rule in zip(forms, groups, per_sample)]
    tables = strata_tables(dict(zip(names, grids)), spp)

    def trace(pixels, gen):
        drawn = draw_groups(groups, forms, spp, strategy, gen, len(pixels))
        uniforms, orders = {}, {}
        for name, dim, form, rule, (draws, order) in zip(names, groups, forms, per_sample, drawn):
            uniforms[name] = draws if rule else built(form.build(draws, spp, dim), len(pixels), dim)
            orders[name] = order
        return _kernels.pixel_means_strata(
            (uniforms["pixel"], uniforms.get("lens"), uniforms.get("time")),
            (orders.get("lens"), orders.get("time")), tables, pixels, *scene_args)
    return trace


def strata_tables(grids, spp):
    """(stratified, cells (5, spp), counts (5,), scales (5,)) of the kernel's five
    columns from each group's grid (cells in C order, as `samplers.jittered` places
    point i). A group without a grid is one cell: (u + 0) * 1 is u exactly."""
    cells, counts = np.zeros((5, spp)), np.ones(5)
    for name, grid in grids.items():
        if grid is None:
            continue
        for column, cell, size in zip(_COLUMNS[name], np.unravel_index(np.arange(spp), grid), grid):
            cells[column], counts[column] = cell, size
    # an integer division per sample would cost more than the whole ray: tabled once,
    # with exact reciprocals where the count is a power of two
    scales = np.array([1.0 / c if (int(c) & (int(c) - 1)) == 0 else 0.0 for c in counts])
    return any(grid is not None for grid in grids.values()), cells, counts, scales
