"""Samples of the samplers drawn as one pattern per group (oa, oa-jittered, sobol,
halton) from the render's Philox streams (numba), number for number as
`raytrace.streams.array_samples` makes them.
"""

from __future__ import annotations

import numpy as np

from samplers.kernels import jit as _jit

from ._fill import _padding
from ._fill_oa import _oa_pattern
from ._fill_qmc import _halton_pattern, _shifted_pattern, _sobol_pattern


@_jit
def fill_array_streams(first, block, spp, scratch, pixels, key0, key1, lens, has_time, permute_lens,
                       permute_time, lens_order, time_order, time_u, groups, kind, base, weights,
                       words, draws, levels, offsets, buf, t_open, t_close):
    """Groups drawn as one pattern each (`raytrace.streams.array_samples`): per pixel its
    padding orders (purpose 1) and one pattern of ``kind`` (4 oa, 5 oa-jittered, 6 sobol,
    7 halton, 8 a shifted table) per row of ``groups`` (purpose, dim, its dimensions' kernel rows, -1
    unused), then per sample the patterns' points, the lens and time groups read
    through their padding orders. ``base`` is the kind's integer table (the Bose array
    and ranks, Sobol's direction numbers, Halton's bases and digit counts, the groups'
    shifted tables side by side), ``weights``
    Halton's digit weights; ``draws``, ``levels`` and ``offsets`` are work space."""
    s = levels.shape[1]
    for q_ in range(block):
        p = np.uint64(pixels[first + q_])
        if permute_lens or permute_time:
            _padding(p, spp, key0, key1, False, permute_lens, permute_time, lens_order, time_order,
                     time_u, words)
        offset = 0                         # a shifted table's first column of this group
        for g in range(groups.shape[0]):
            purpose, dim, cols = groups[g, 0], groups[g, 1], groups[g, 2:]
            if kind == 8:
                _shifted_pattern(p, purpose, dim, cols, spp, base, offset, key0, key1, buf)
                offset += dim
            elif kind == 6:
                _sobol_pattern(p, purpose, dim, cols, spp, base, key0, key1, words, draws[0],
                               draws[1], buf)
            elif kind == 7:
                _halton_pattern(p, purpose, dim, cols, spp, base, weights, key0, key1, words,
                                offsets[0], offsets[1], buf[5], buf)
            else:
                _oa_pattern(p, purpose, dim, cols, spp, s, kind == 4, base, key0, key1, words,
                            draws, levels, offsets, buf)
        for j in range(spp):
            k = q_ * spp + j
            scratch[0, k] = buf[0, j]
            scratch[1, k] = buf[1, j]
            if lens:
                i = lens_order[j] if permute_lens else j
                scratch[2, k] = buf[2, i]
                scratch[3, k] = buf[3, i]
            scratch[4, k] = t_open
            if has_time:
                i = time_order[j] if permute_time else j
                scratch[4, k] = t_open + buf[4, i] * (t_close - t_open)
