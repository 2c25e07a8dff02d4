"""Adaptive sampling from the lecture, under a ray budget.

- `four_corners`: Whitted-style adaptive supersampling. Rays go through pixel
  corners (shared by neighbours); a (sub)pixel whose four corner values differ by more
  than ``threshold`` splits into four, down to ``max_depth``; every leaf takes the mean
  of its corners and a pixel the area-weighted mean of its leaves. Deterministic.
  Pinhole and static scenes only: corner rays have no lens point or time to stand for.
- `variance_adaptive`: a pilot pass of ``pilot`` stratified samples per pixel; of the
  rest of the budget half is spread evenly and half allocated in proportion to each
  pixel's pilot standard deviation (Neyman allocation, which minimises the summed
  variance; the even half is the defensive share that keeps pixels whose pilot missed
  an edge from starving), then a second stratified pass. With ``independent_pilot=True`` (the standard fix) the estimate uses only the
  second pass, every pixel getting at least one sample there, so it is unbiased: the
  allocation depends only on the pilot. Pooling pilot and second pass reuses the
  samples that chose the allocation and is biased; the table measures by how much.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from samplers import as_generator, check_int

from .camera import ThinLensCamera
from .renderer import trace_pixels
from .samples import sample_groups
from .worlds import shade, world_in_camera


@dataclass(frozen=True)
class AdaptiveResult:
    """``image`` (rows, columns); ``rays`` traced in all; ``rays_per_pixel`` (rows, columns)
    for the variance pass, or ``depth`` (rows, columns): deepest split per pixel."""

    image: np.ndarray
    rays: int
    per_pixel: np.ndarray


def check_four_corners(scene, budget):
    """Raise ValueError unless four-corner sampling can run on ``scene`` within ``budget``."""
    if sample_groups(scene) != (2,):
        raise ValueError("four-corners adaptive sampling needs a pinhole, static scene: corner "
                         f"rays stand for no lens point or time (scene {scene.name!r})")
    cols, rows = scene.camera.resolution
    first = (cols + 1) * (rows + 1)
    if float(budget) * cols * rows < first:
        raise ValueError(f"budget must be at least {first / (cols * rows):.3f} rays per pixel "
                         f"(one ray per pixel corner), got {budget}")


def check_variance_adaptive(budget, pilot=4, independent_pilot=True):
    """Raise ValueError unless the two passes fit in ``budget`` rays per pixel."""
    budget = check_int(budget, "budget")
    pilot = check_int(pilot, "pilot", minimum=2)
    if budget < pilot + (1 if independent_pilot else 0):
        raise ValueError(f"budget must be >= pilot + 1 = {pilot + 1} rays per pixel, got {budget}")
    return budget, pilot


def four_corners(scene, budget, *, threshold=0.1, max_depth=3):
    """Whitted's four-corner adaptive supersampling within ``budget`` rays per pixel.

    Parameters
    ----------
    scene : Scene or str
        Pinhole and static (no lens, nothing moving during the shutter).
    budget : float
        Average rays per pixel, at least the (columns + 1)(rows + 1) / pixels of the
        first pass. Splits are taken in order of contrast until the next one could
        exceed the budget.
    threshold : float
        Largest corner difference a (sub)pixel may keep without splitting.
    max_depth : int
        Deepest subdivision (a pixel becomes at most 4**max_depth leaves).

    Returns
    -------
    AdaptiveResult
        ``per_pixel`` holds the deepest split level in each pixel.

    References
    ----------
    .. [1] T. Whitted, "An improved illumination model for shaded display",
       Communications of the ACM 23(6), 1980.
    """
    from .scene import load_scene

    scene = load_scene(scene)
    check_four_corners(scene, budget)
    max_depth = check_int(max_depth, "max_depth", minimum=0)
    camera = ThinLensCamera(scene.camera)
    cols, rows = camera.columns, camera.rows
    scale = 2**max_depth
    total_budget = float(budget) * cols * rows
    fine = np.full((rows * scale + 1, cols * scale + 1), np.nan)   # corner values, fine grid
    world = world_in_camera(scene.world, camera)

    def trace(iy, ix):
        """Trace the untraced corners among fine-grid indices (iy, ix); return their count."""
        need = np.isnan(fine[iy, ix])
        key = np.unique(iy[need] * fine.shape[1] + ix[need])
        if key.size == 0:
            return 0
        y, x = np.divmod(key, fine.shape[1])
        origins, directions = camera.camera_rays(x / scale, y / scale)
        fine[y, x] = shade(world, origins, directions)
        return key.size

    # cells of the current level: (row, column) in units of the level's cell size
    r, c = np.divmod(np.arange(rows * cols), cols)
    size = scale
    rays = trace(*np.meshgrid(np.arange(rows + 1) * scale, np.arange(cols + 1) * scale, indexing="ij"))
    image = np.zeros(rows * cols)
    depth = np.zeros(rows * cols, dtype=int)
    owner = np.arange(rows * cols)
    weight = 1.0
    for level in range(max_depth + 1):
        y0, x0 = r * size, c * size
        corners = np.stack([fine[y0, x0], fine[y0, x0 + size], fine[y0 + size, x0],
                            fine[y0 + size, x0 + size]])
        contrast = corners.max(axis=0) - corners.min(axis=0)
        split = (contrast > threshold) if level < max_depth else np.zeros(len(r), bool)
        if split.any():
            # at most five new corners per split; most contrast first, within the budget
            order = np.flatnonzero(split)[np.argsort(-contrast[split], kind="stable")]
            room = int((total_budget - rays) // 5)
            split[:] = False
            split[order[:max(room, 0)]] = True
        leaf = ~split
        np.add.at(image, owner[leaf], weight * corners[:, leaf].mean(axis=0))
        if not split.any():
            break
        half = size // 2
        r, c, owner = r[split], c[split], owner[split]
        depth[owner] = level + 1
        r = np.concatenate([2 * r, 2 * r, 2 * r + 1, 2 * r + 1])
        c = np.concatenate([2 * c, 2 * c + 1, 2 * c, 2 * c + 1])
        owner = np.tile(owner, 4)
        size, weight = half, weight / 4
        y0, x0 = r * size, c * size
        rays += trace(np.concatenate([y0, y0 + size, y0, y0 + size]),
                      np.concatenate([x0, x0, x0 + size, x0 + size]))
    return AdaptiveResult(image.reshape(rows, cols), int(rays), depth.reshape(rows, cols))


def neyman_allocation(sigma, total, minimum=0):
    """Integers n_p >= minimum summing to ``total`` with n_p - minimum proportional to
    sigma_p (largest remainders); uniform when every sigma is 0.

    Examples
    --------
    >>> neyman_allocation(np.array([0.0, 1.0, 3.0]), 10, minimum=1).tolist()
    [1, 3, 6]
    """
    sigma = np.asarray(sigma, dtype=np.float64)
    spare = total - minimum * len(sigma)
    if spare < 0:
        raise ValueError(f"total {total} cannot give {minimum} to each of {len(sigma)} pixels")
    share = sigma / sigma.sum() if sigma.sum() > 0 else np.full(len(sigma), 1 / len(sigma))
    exact = spare * share
    n = np.floor(exact).astype(int)
    left = spare - n.sum()
    n[np.argsort(-(exact - n), kind="stable")[:left]] += 1
    return n + minimum


def variance_adaptive(scene, budget, *, pilot=4, sampler="jittered", independent_pilot=True,
                      rng=None):
    """Two passes under ``budget`` rays per pixel: a pilot, then Neyman allocation.

    Parameters
    ----------
    scene : Scene or str
    budget : int
        Average rays per pixel, at least ``pilot + 1`` (``pilot`` when pooling).
    pilot : int
        Pilot samples per pixel (at least 2, for a standard deviation).
    sampler : str
        Stratified sampler of both passes (shuffled pixel/lens/time groups).
    independent_pilot : bool
        True: the estimate is the second pass alone (unbiased). False: pilot and
        second pass pooled (biased; kept to be measured).
    rng : {None, int, SeedSequence, Generator}, optional

    Returns
    -------
    AdaptiveResult
        ``per_pixel`` holds the rays each pixel received in all.
    """
    from .scene import load_scene

    scene = load_scene(scene)
    budget, pilot = check_variance_adaptive(budget, pilot, independent_pilot)
    # Defensive allocation: half the second pass spread evenly (at least one sample, so
    # the independent estimate exists everywhere and pixels whose pilot missed an edge
    # still look again), half in proportion to the pilot's standard deviation.
    minimum = max(1 if independent_pilot else 0, (budget - pilot) // 2)
    gen = as_generator(rng)
    camera = ThinLensCamera(scene.camera)
    pixels = np.arange(camera.columns * camera.rows)
    world = world_in_camera(scene.world, camera)
    first = trace_pixels(scene, camera, world, pixels, sampler, pilot, "shuffled", gen)
    sigma = first.std(axis=1, ddof=1)
    extra = neyman_allocation(sigma, (budget - pilot) * len(pixels), minimum)
    sums = np.zeros(len(pixels))
    for count in np.unique(extra[extra > 0]):
        group = pixels[extra == count]
        sums[group] = trace_pixels(scene, camera, world, group, sampler, int(count),
                                   "shuffled", gen).sum(axis=1)
    if independent_pilot:
        image = sums / extra
    else:
        image = (sums + first.sum(axis=1)) / (extra + pilot)
    shape = (camera.rows, camera.columns)
    return AdaptiveResult(image.reshape(shape), int(pilot * len(pixels) + extra.sum()),
                          (extra + pilot).reshape(shape))
