"""Render a scene: per pixel, spp camera samples from a sampler, in bounded chunks."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
import os
from typing import NamedTuple

import numpy as np

from samplers import as_generator, check_int, check_memory, resolve

from ._cancel import stop_check
from ._compile_note import tell_if_compiling
from .camera import ThinLensCamera
from .engine.choice import NUMBA_MIN_RAYS, choose_engine, kernels_loaded
from .engine.plan import render_key, stream_plan, stream_samples, tile_generator, tile_pixels
from .samples import camera_samples, check_screen_strategy, sample_groups
from .vocabulary import DEFAULT_STRATEGY, check_strategy
from .worlds import shade, world_in_camera

CHUNK_RAYS = 1 << 16          # ~64k rays a chunk: measured ~7x faster than one huge array
# bytes one ray in flight costs (samples, ray arrays, hits, temporaries): 140-175 B
# measured (peak RSS of one pixel at 2**20 and 2**22 spp, numpy and compiled engines)
RAY_BYTES = 256


def render_memory(scene, spp, workers=1, chunk_rays=CHUNK_RAYS):
    """Bytes a render of ``scene`` at ``spp`` needs at its peak, about (an estimate).

    The image, and ``workers`` chunks in flight of ``max(chunk_rays, spp)`` rays each
    (a chunk holds whole pixels, so one pixel's ``spp`` rays at least).
    """
    columns, rows = scene.camera.resolution
    in_flight = min(columns * rows * spp, max(chunk_rays, spp))
    return 8 * columns * rows + workers * in_flight * RAY_BYTES


def trace_pixels(scene, camera, world, pixels, sampler, spp, strategy, gen, screen_seed=None,
                 samples=None):
    """Values of ``spp`` camera samples in each of ``pixels`` (flat indices): (P, spp).

    ``world`` is the scene's world brought into camera space (`world_in_camera`), or
    a mesh world, which is traced in world space. ``samples`` (P, spp, d), when given,
    are traced instead of drawing the sampler's from ``gen``.
    """
    sampler = resolve(sampler)
    groups = sample_groups(scene)
    has_lens, has_time = len(groups) > 1 and groups[1] == 2, groups[-1] == 1
    t_open, t_close = scene.camera.shutter
    columns = camera.columns
    s = samples if samples is not None else camera_samples(
        scene, sampler, spp, strategy, gen, len(pixels), pixels, screen_seed)
    raster_x = (s[..., 0] + (pixels % columns)[:, None]).ravel()
    raster_y = (s[..., 1] + (pixels // columns)[:, None]).ravel()
    lens = s[..., 2:4].reshape(-1, 2) if has_lens else None
    if world.kind == "mesh":
        origins, directions = camera.rays(raster_x, raster_y, lens)
    else:                                   # ``world`` is already in camera space
        origins, directions = camera.camera_rays(raster_x, raster_y, lens)
    times = None
    if has_time:
        times = t_open + s[..., -1].reshape(-1) * (t_close - t_open)
    elif t_open != 0.0:
        times = np.full(len(raster_x), t_open)
    return shade(world, origins, directions, times).reshape(len(pixels), spp)


def check_render_args(sampler, spp, strategy):
    """(SamplerInfo, spp) of a render's arguments, checked."""
    sampler = resolve(sampler)
    spp = check_int(spp, "spp")
    check_strategy(strategy)
    check_screen_strategy(sampler, strategy)
    sampler.check_spp(spp)
    return sampler, spp


def render(scene, sampler="jittered", spp=16, *, strategy=DEFAULT_STRATEGY, rng=None, world=None,
           chunk_rays=CHUNK_RAYS, workers=None, engine="auto", region=None):
    """Render ``scene`` with ``spp`` samples per pixel, a fresh pattern per pixel.

    Parameters
    ----------
    scene : Scene or str
        A scene or a built-in scene name / scene file.
    sampler : str, callable or SamplerInfo, optional
        A name from `samplers.names` (or anything `samplers.resolve` takes).
    spp : int, optional
        Samples per pixel, ``>= 1``.
    strategy : {'shuffled', 'joint', 'identity'}, optional
        'shuffled': pixel, lens and time each stratified alone and paired by random
        permutations (padding); 'joint': the sampler draws all used dimensions at
        once (grid4d, nrooks, sobol); 'identity': the groups paired in index order,
        which correlates pixel and lens (the lecture's artefact).
    rng : {None, int, SeedSequence, Generator}, optional
        Source of randomness, normalised with `numpy.random.default_rng`; the render
        draws its one 64-bit key from it (`raytrace.engine.plan`).
    world : object, optional
        A world replacing the scene's (for example a `MeshWorld`).
    chunk_rays : int, optional
        Rays per chunk; memory stays bounded for any resolution and spp (a chunk's
        arrays take a few MB; at most ``workers`` chunks are alive at once). Inside a
        `raytrace.cancellable` block, the render asks before each chunk whether to stop.
    workers : int, optional
        Threads rendering chunks (default: the machine's cores).
    engine : {'auto', 'numpy', 'numba'}, optional
        'numpy' traces with array operations (the reference implementation); 'numba'
        with compiled kernels that repeat its arithmetic (same image to 1e-12, tested;
        2-5x the rays per second, `benchmarks/render.py`); 'auto' picks numba for
        analytic worlds once this process has loaded the kernels, or once its renders
        add up to 2**21 rays (where their ~0.6 s load pays for itself). Both see the
        same camera samples: a sampler whose `samplers.CompiledForm` has a
        `samplers.StreamPattern` is drawn from the render's Philox streams by its
        pattern (compiled in the kernel, in numpy on the numpy engine); the kernels
        build the samples of any other form from its own draws, and trace any other
        sampler's numpy samples.
    region : (x0, y0, x1, y1), optional
        Render only the window of columns x0 .. x1 - 1 and rows y0 .. y1 - 1; its
        pixels are those of the whole render, bit for bit.

    Returns
    -------
    ndarray, shape (rows, columns), float64
        Mean value per pixel (box filter over pixel x aperture x shutter); with
        ``region``, shape (y1 - y0, x1 - x0).

    Notes
    -----
    Only the dimensions the scene uses are drawn (`sample_groups`): a pinhole scene
    draws 2D pixel samples, a lens adds 2, a moving world with an open shutter adds
    time. Every random number is a function of the render's key and the pixel (or the
    pixel's tile, for samplers drawn by numpy; `raytrace.engine.plan`), so the same seed
    gives the same image for any chunk size, number of workers, engine and window.
    """
    from .scene import load_scene

    scene = load_scene(scene)
    sampler, spp = check_render_args(sampler, spp, strategy)
    chunk_rays = check_int(chunk_rays, "chunk_rays")
    workers = os.cpu_count() or 1 if workers is None else check_int(workers, "workers")
    camera = ThinLensCamera(scene.camera)
    columns, rows = camera.columns, camera.rows
    window = _check_region(region, columns, rows)
    check_memory(render_memory(scene, spp, workers, chunk_rays),
                 f"a render at spp = {spp} ({workers} chunks of at least {spp} rays in flight)")
    draws = _render_draws(scene, sampler, spp, strategy, rng)
    world = world_in_camera(scene.world if world is None else world, camera)
    x0, y0, x1, y1 = window
    wanted = (np.arange(y0, y1)[:, None] * columns + np.arange(x0, x1)[None, :]).ravel()
    kernel = None
    if choose_engine(engine, world, len(wanted) * spp) == "numba":
        tell_if_compiling()                   # a cold cache: tens of seconds, once
        from .engine.kernel import kernel_tracer

        kernel = kernel_tracer(scene, camera, world, sampler, spp, strategy, draws.screen_seed,
                               draws.plan, draws.key)
    image = np.empty(columns * rows)
    render_chunk = _chunk_renderer(image, kernel, (scene, camera, world), sampler, spp, strategy,
                                   draws)
    jobs = _jobs(draws.plan, wanted, spp, chunk_rays)
    if workers == 1 or len(jobs) == 1:
        for job in jobs:
            render_chunk(job)
    else:
        # numpy and the kernels release the GIL, so threads share the cores.
        with ThreadPoolExecutor(max_workers=workers) as pool:
            list(pool.map(render_chunk, jobs))
    # a window is returned as its own array, not a view into the whole image's buffer
    return np.ascontiguousarray(image.reshape(rows, columns)[y0:y1, x0:x1])


def _jobs(plan, wanted, spp, chunk_rays):
    """The chunks of a render of the flat pixel indices ``wanted``: pixels, any of them
    in any chunk, for a streamed sampler; whole tiles (each its own Generator) for a
    numpy-drawn one."""
    if plan is not None:
        per_chunk = max(1, chunk_rays // spp)
        return [wanted[i:i + per_chunk] for i in range(0, len(wanted), per_chunk)]
    tile = tile_pixels(spp)
    tiles = np.unique(wanted // tile)
    per_chunk = max(1, chunk_rays // (spp * tile))
    return [tiles[i:i + per_chunk] for i in range(0, len(tiles), per_chunk)]


def _chunk_renderer(image, kernel, view, sampler, spp, strategy, draws):
    """The function that renders one job of `_jobs` into ``image``: through the compiled
    ``kernel`` or, without one, the numpy engine; ``view`` is (scene, camera, world in
    camera space). It asks a `cancellable` block before each chunk whether to stop."""
    scene, camera, world = view
    total = len(image)
    stop = stop_check() or (lambda: None)

    def render_chunk(job):
        stop()
        if draws.plan is not None:
            if kernel is not None:
                image[job] = kernel(job)
                return
            values = trace_pixels(scene, camera, world, job, sampler, spp, strategy, None,
                                  samples=_streamed_samples(draws, job, spp))
            image[job] = values.mean(axis=1)
            return
        for t in job:
            if kernel is not None:
                tile = tile_pixels(spp)
                pixels = np.arange(t * tile, min((t + 1) * tile, total))
                image[pixels] = kernel(pixels, tile_generator(draws.key, t))
                continue
            pixels, samples = _tile_samples(scene, sampler, spp, strategy, draws, t, total)
            values = trace_pixels(scene, camera, world, pixels, sampler, spp, strategy, None,
                                  samples=samples)
            image[pixels] = values.mean(axis=1)
    return render_chunk


def render_samples(scene, sampler="jittered", spp=16, *, strategy=DEFAULT_STRATEGY, rng=None,
                   pixels=None):
    """The camera samples `render` traces in ``pixels``, exactly: same arguments, same draws.

    Parameters
    ----------
    scene : Scene or str
        A scene or a built-in scene name / scene file.
    sampler : str, callable or SamplerInfo, optional
        A name from `samplers.names` (or anything `samplers.resolve` takes).
    spp : int, optional
        Samples per pixel, ``>= 1``.
    strategy : {'shuffled', 'joint', 'identity'}, optional
        How the pixel, lens and time groups are paired, as in `render`.
    rng : {None, int, SeedSequence, Generator}, optional
        The ``rng`` of the render whose samples are wanted, normalised with
        `numpy.random.default_rng`; a Generator must be in the state the render's was
        (both draw from it), so a seed is the simplest way to name a render.
    pixels : array_like of int, shape (P, 2), optional
        (column, row) pairs, ``0 <= column < columns`` and ``0 <= row < rows`` (the
        ``pixels=`` of a screen sampler, and the order of `render`'s ``region``),
        repeats allowed; default: every pixel, row by row (flat index
        ``row * columns + column``).

    Returns
    -------
    ndarray, shape (P, spp, sum(sample_groups(scene))), float64
        In [0, 1): for each pixel its ``spp`` samples in the order the render traces
        them, the columns those of `camera_samples` (pixel x, y within the pixel, then
        lens u, v when the aperture is open, then time when something moves while the
        shutter is open).

    Notes
    -----
    A render's samples are a function of its key and the pixel (samplers drawn from the
    Philox streams) or the pixel's tile (samplers drawn by numpy; the whole tile is drawn
    and the pixel's rows taken), `raytrace.engine.plan`; the key and a screen sampler's seed
    are drawn from ``rng`` as `render` draws them. So the samples do not depend on the
    render's ``world``, ``chunk_rays``, ``workers``, ``engine`` or ``region``: both
    engines trace these (the numba kernels draw the same streams, tested to 1e-12), and
    re-tracing them gives the render's pixels (`tests/raytrace/test_render_samples.py`).
    `camera_samples` is another draw from the same distribution, not a render's.

    Examples
    --------
    The samples ``render(scene, "jittered", 16, rng=7)`` traces in two of its pixels,
    column 5 of row 3 among them: 16 each, in the pixel (2) and on the lens (2), and
    jittered puts one in each of the pixel's 4 x 4 strata.

    >>> import raytrace
    >>> scene = raytrace.scene.variant("rect-defocus", resolution=[8, 6])
    >>> samples = raytrace.render_samples(scene, "jittered", 16, rng=7, pixels=[(0, 0), (5, 3)])
    >>> samples.shape
    (2, 16, 4)
    >>> len({(int(4 * x), int(4 * y)) for x, y in samples[1, :, :2]})
    16
    """
    from .scene import load_scene

    scene = load_scene(scene)
    sampler, spp = check_render_args(sampler, spp, strategy)
    columns, rows = scene.camera.resolution
    wanted = _check_pixels(pixels, columns, rows)
    dim = sum(sample_groups(scene))
    # the samples kept, and one render chunk's rays in flight while a tile is drawn
    check_memory(8 * dim * spp * len(wanted) + RAY_BYTES * max(CHUNK_RAYS, spp),
                 f"the samples of {len(wanted)} pixels at spp = {spp}", "; ask for fewer pixels")
    draws = _render_draws(scene, sampler, spp, strategy, rng)
    out = np.empty((len(wanted), spp, dim))
    stop = stop_check() or (lambda: None)          # a `cancellable` block, asked every chunk
    if draws.plan is not None:
        # in render-sized chunks, so the streams' words are never held for all pixels
        per_chunk = max(1, CHUNK_RAYS // spp)
        for i in range(0, len(wanted), per_chunk):
            stop()
            out[i:i + per_chunk] = _streamed_samples(draws, wanted[i:i + per_chunk], spp)
        return out
    tiles = wanted // tile_pixels(spp)
    for t in np.unique(tiles):
        stop()
        in_tile, samples = _tile_samples(scene, sampler, spp, strategy, draws, t, columns * rows)
        mine = tiles == t
        out[mine] = samples[wanted[mine] - in_tile[0]]
    return out


def _check_pixels(pixels, columns, rows):
    """Flat indices (P,) of ``pixels``, (column, row) pairs (None: every pixel), checked."""
    if pixels is None:
        return np.arange(columns * rows)
    pairs = np.asarray(pixels)
    if pairs.size == 0:
        return np.zeros(0, dtype=np.intp)
    if pairs.dtype.kind not in "iu":
        first = pairs.reshape(-1)[:2].tolist()
        raise TypeError(f"pixels must be integer (column, row) pairs, got dtype {pairs.dtype} "
                        f"(first values {first})")
    if pairs.ndim != 2 or pairs.shape[1] != 2:
        raise ValueError(f"pixels must have shape (P, 2), (column, row) pairs, got shape "
                         f"{pairs.shape}; one pixel is [(column, row)]")
    outside = (pairs[:, 0] < 0) | (pairs[:, 0] >= columns) | (pairs[:, 1] < 0) | (pairs[:, 1] >= rows)
    if outside.any():
        column, row = pairs[np.argmax(outside)]
        raise ValueError(f"pixels must be (column, row) pairs with 0 <= column < {columns} and "
                         f"0 <= row < {rows} (the image is {columns} x {rows}), got "
                         f"({column}, {row})")
    return pairs[:, 1].astype(np.intp) * columns + pairs[:, 0].astype(np.intp)


class _Draws(NamedTuple):
    """What a render draws from its ``rng`` before any pixel, and the plan of its streams."""
    screen_seed: int | None   # a screen sampler's one seed of the image, else None
    key: int                  # the render's Philox key (`raytrace.engine.plan`)
    plan: object              # the `raytrace.engine.plan.Plan` of its streams, or None: tiles
    where: str = "a sampler"  # the sampler, as errors name it


def _render_draws(scene, sampler, spp, strategy, rng):
    """The `_Draws` of a render of checked arguments: the one place that draws from
    ``rng``, so `render` and `render_samples` see the same seed, key and plan."""
    gen = as_generator(rng)
    # a screen sampler draws every chunk from the image's one seed; the order of the
    # draws (seed, then key) is part of what a seed's image is: changing it changes them all
    screen_seed = int(gen.integers(0, 2**63)) if sampler.screen else None
    key = render_key(gen)
    plan = stream_plan(sampler, strategy, sample_groups(scene), spp)
    return _Draws(screen_seed, key, plan, f"sampler {sampler.where}")


def _streamed_samples(draws, pixels, spp):
    """(P, spp, d) samples of ``pixels`` (flat indices) from the streams of ``draws.plan``."""
    return stream_samples(draws.key, pixels, spp, draws.plan, draws.where)


def _tile_samples(scene, sampler, spp, strategy, draws, t, total):
    """(pixels, samples (P, spp, d)) of tile ``t`` of an image of ``total`` pixels, drawn
    from the tile's generator: the whole tile at once, as its draws depend on the count."""
    tile = tile_pixels(spp)
    pixels = np.arange(t * tile, min((t + 1) * tile, total))
    return pixels, camera_samples(scene, sampler, spp, strategy, tile_generator(draws.key, t),
                                  len(pixels), pixels, draws.screen_seed)


def _check_region(region, columns, rows):
    """(x0, y0, x1, y1) of ``region`` (None: the whole image), checked against the image."""
    if region is None:
        return 0, 0, columns, rows
    try:
        x0, y0, x1, y1 = (int(v) for v in region)
        exact = all(int(v) == v for v in region)
    except (TypeError, ValueError):
        raise TypeError(f"region must be four integers (x0, y0, x1, y1), got {region!r}") from None
    if not exact or not (0 <= x0 < x1 <= columns and 0 <= y0 < y1 <= rows):
        raise ValueError(f"region must be (x0, y0, x1, y1) with 0 <= x0 < x1 <= {columns} and "
                         f"0 <= y0 < y1 <= {rows} (the image is {columns} x {rows}), got {region!r}")
    return x0, y0, x1, y1


def prefer_compiled(rays):
    """Load the compiled kernels when ``rays`` of coming work pay for their start-up
    (about 0.55 s), so that engine='auto' picks them from then on in this process and in
    the processes forked from it; returns the engine 'auto' will now choose."""
    if rays < NUMBA_MIN_RAYS and not kernels_loaded():
        return "numpy"
    from samplers.kernels import available

    if not available():
        return "numpy"
    if not kernels_loaded():
        import dataclasses

        from .scene import load_scene

        scene = load_scene("checker-front")
        one = dataclasses.replace(scene, camera=dataclasses.replace(scene.camera, resolution=(1, 1)))
        render(one, spp=1, rng=0, workers=1, engine="numba")    # render()'s own sampler
    return "numba"
