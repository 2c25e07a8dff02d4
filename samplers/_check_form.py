"""`check_form`: the plugin authors' check that a sampler's `CompiledForm` is true to it."""

from __future__ import annotations

import numpy as np

from ._registry import info
from ._source import check_points


def check_form(name, *, counts=(1, 2, 7, 16, 64), dims=None, batches=(1, 3), seeds=(0, 1)):
    """Check that sampler ``name``'s `CompiledForm` draws what its function draws and
    builds the points it returns, bit for bit; raise ValueError naming the first case
    that differs.

    For every point count in ``counts`` (each moved up to the next count the sampler
    takes), dimension in ``dims`` (default: the sampler's own dimensions, or 1, 2 and
    its default), batch and seed: ``form.points(default_rng(seed), batch, n, dim)``
    must equal ``function(n, dim, rng=seed, batch=batch)`` (shape, dtype float64 and
    every value; a 'screen' form's pixels and resolution are passed to both), and the
    generator must be left where the function leaves it (a form
    that draws one number more or less changes every later sample of a render). Plugin authors
    call it in their tests; `samplers.register` does not, as it costs a few renders'
    time.

    A form with a `StreamPattern` is checked too (`check_pattern`), for every count and
    dimension its ``tables`` serve.

    Examples
    --------
    >>> check_form("jittered")
    """
    entry = info(name)
    form = entry.compiled
    if form is None:
        raise ValueError(f"sampler {name!r} has no CompiledForm to check (register it with compiled=)")
    if dims is None:
        dims = entry.dims if entry.dims is not None else sorted({1, 2, entry.default_dim})
    for n in counts:
        while not entry.accepts(n):
            n += 1
        for dim in dims:
            for batch in batches:
                for seed in seeds:
                    where = f"n={n}, dim={dim}, batch={batch}, seed={seed}"
                    screen = _screen_case(form, batch, seed)
                    if screen:
                        where += f", pixels={screen['pixels'].tolist()}, resolution={screen['resolution']}"
                    expected = entry(n, dim, rng=seed, batch=batch, **screen)
                    gen = np.random.default_rng(seed)
                    got = np.asarray(form.points(gen, batch, n, dim, **screen))
                    if got.shape != expected.shape or got.dtype != np.float64:
                        raise ValueError(f"the form of {name!r} builds {got.dtype} {got.shape} where "
                                         f"the sampler returns {expected.dtype} {expected.shape} ({where})")
                    if not np.array_equal(got, expected):
                        wrong = int(np.count_nonzero(got != expected))
                        raise ValueError(f"the form of {name!r} builds other points than the sampler: "
                                         f"{wrong} of {got.size} values differ ({where})")
                    after = np.random.default_rng(seed)
                    entry(n, dim, rng=after, batch=batch, **screen)
                    if gen.random() != after.random():
                        raise ValueError(f"the form of {name!r} takes other numbers from the generator "
                                         f"than the sampler does ({where}): its draw must take "
                                         "exactly what the sampler takes, in the same order")
            if form.pattern is not None:
                check_pattern(name, n, dim, seeds=seeds)


def check_pattern(name, n, dim, *, seeds=(0, 1), pixels=(0, 1, 2, 1000003)):
    """Check sampler ``name``'s `StreamPattern` for n points in dim dimensions (nothing
    where its ``tables`` do not serve them); raise ValueError naming what differs.

    For each seed (the render key) and purpose 2, 3 and 4: the numpy pattern's points of
    ``pixels`` (flat indices) must be floats in [0, 1) of shape (pixels, n, dim); the
    compiled pattern must write the same values bit for bit, for the block of all the
    pixels and for each pixel alone (a pixel's points may depend on nothing but the
    pixel: that is what makes a window of a render the same pixels as the whole); and
    two pixels' patterns must differ (a pattern that ignores its pixel or its key
    makes every pixel alike).
    """
    form = info(name).compiled
    tables = form.pattern.tables_for(n, dim)
    if tables is None:
        return
    compiled = form.pattern.compiled()
    where = np.asarray(pixels, dtype=np.int64)
    for key in seeds:
        words = (np.uint64(key & 0xFFFFFFFF), np.uint64(key >> 32))
        for purpose in (2, 3, 4):
            case = f"n={n}, dim={dim}, key={key}, purpose={purpose}"
            points = check_points(form.pattern.numpy(key, where, n, dim, purpose, tables),
                                  (len(where), n, dim), f"the numpy pattern of {name!r} made")
            whole = np.full((dim, len(where) * n), np.nan)
            compiled(where, 0, len(where), n, dim, purpose, *words, *tables, whole)
            alone = np.full((dim, len(where) * n), np.nan)
            for q in range(len(where)):
                one = np.full((dim, n), np.nan)
                compiled(where, q, 1, n, dim, purpose, *words, *tables, one)
                alone[:, q * n:(q + 1) * n] = one
            expected = points.reshape(-1, dim).T
            for what, got in (("the block of pixels", whole), ("each pixel alone", alone)):
                if not np.array_equal(got, expected):
                    wrong = int(np.count_nonzero(got != expected))
                    raise ValueError(f"the compiled pattern of {name!r} writes other points than its "
                                     f"numpy pattern for {what}: {wrong} of {got.size} values differ "
                                     f"({case})")
            if n * dim > 1 and np.array_equal(points[0], points[-1]):
                raise ValueError(f"the pattern of {name!r} gives pixels 0 and {pixels[-1]} the same "
                                 f"points ({case}): a pattern must draw from its pixel's words")


def _screen_case(form, batch, seed):
    """A screen form's pixels and resolution: ``batch`` distinct pixels of a 13 x 6
    image (odd sizes, so the Morton tile is not the image), chosen by ``seed``."""
    if form.layout != "screen":
        return {}
    resolution = (13, 6)
    flat = np.random.default_rng(seed).choice(resolution[0] * resolution[1], size=batch, replace=False)
    return {"pixels": np.stack([flat % resolution[0], flat // resolution[0]], axis=1),
            "resolution": resolution}
