"""Camera samples: which dimensions a scene uses, and the numpy samples for them.

Shared by the numpy path (`render.trace_pixels`) and the compiled path
(`raytrace.engine`), so that both lay the samples out the same way: pixel (2),
then lens (2) when the aperture is open, then time (1) when something moves while the
shutter is open.
"""

from __future__ import annotations

import numpy as np

from samplers import group_samplers, resolve, stratified_groups


def sample_groups(scene) -> tuple[int, ...]:
    """Dimensions the scene uses, in order: pixel (2), lens (2) if R > 0, time (1) if
    the shutter is open for a while and something moves."""
    groups = [2]
    if scene.camera.aperture_radius_mm > 0:
        groups.append(2)
    shutter = scene.camera.shutter
    if shutter[1] > shutter[0] and scene.world.moving:
        groups.append(1)
    return tuple(groups)


def check_screen_strategy(sampler, strategy):
    """A screen sampler draws every dimension at once: ValueError unless 'joint'."""
    if sampler.screen and strategy != "joint":
        raise ValueError(f"sampler {sampler.name!r} lays one sequence over the screen and draws "
                         f"every dimension at once: use strategy='joint', got {strategy!r}")


def camera_samples(scene, sampler, spp, strategy, gen, pixels, where=None, screen_seed=None):
    """(pixels, spp, sum(groups)) samples in [0, 1): pixel, then lens, then time.

    ``sampler`` is a `samplers.SamplerInfo` (`samplers.resolve`); ``pixels`` is the
    number of pixels; a screen sampler also takes ``where``, their flat indices
    (default: the first ``pixels``), and ``screen_seed``, the image's one seed, and
    draws every dimension at once (strategy 'joint').

    This is the low-level draw from ``gen``, the distribution a render's samples have,
    not the samples a render traces: `render` draws most samplers from Philox streams
    of its key and the others from a generator per tile (`raytrace.engine.plan`). For
    exactly a render's samples use `raytrace.render_samples`."""
    sampler = resolve(sampler)
    groups = sample_groups(scene)
    if sampler.screen:
        check_screen_strategy(sampler, strategy)
        columns, rows = scene.camera.resolution
        where = np.arange(pixels) if where is None else np.asarray(where)
        return sampler(spp, sum(groups), rng=np.random.default_rng(screen_seed), batch=pixels,
                       pixels=np.stack([where % columns, where // columns], axis=1),
                       resolution=(columns, rows))
    if strategy == "joint":
        return sampler(spp, sum(groups), rng=gen, batch=pixels)
    pairing = "identity" if strategy == "identity" else "shuffled"
    return stratified_groups(spp, groups, sampler=group_samplers(sampler, groups), rng=gen,
                             pairing=pairing, batch=pixels)

