"""Where a kernel block's samples come from (numba): each routine writes one block of
pixels' camera samples into the scratch rows 0-4 of `raytrace._kernels`, from numpy's
samples, from uniform or jittered uniforms and padding orders, from Owen-scrambled Sobol
digits and seeds, or from the render's Philox streams (`raytrace.streams`), number for
number as the numpy path makes them.
"""

from __future__ import annotations

import numpy as np

from samplers.kernels import jit as _jit
from samplers.kernels import owen_coordinate as _owen, philox4x32_words as _philox
from samplers.kernels import stratum_coordinate as _stratum

_WORD = 2.0 ** -32               # samplers._streams.WORD_SCALE
_U0, _U1 = np.uint64(0), np.uint64(1)


@_jit
def fill_samples(first, block, spp, scratch, samples, time_index, lens, has_time, t_open, t_close):
    """Samples drawn by numpy, (P, spp, d), into the scratch rows 0-4."""
    for q in range(block):
        for j in range(spp):
            k = q * spp + j
            p = first + q
            scratch[0, k] = samples[p, j, 0]
            scratch[1, k] = samples[p, j, 1]
            if lens:
                scratch[2, k] = samples[p, j, 2]
                scratch[3, k] = samples[p, j, 3]
            scratch[4, k] = t_open + samples[p, j, time_index] * (t_close - t_open) if has_time else t_open


@_jit
def fill_strata(first, block, spp, scratch, uniforms_pixel, uniforms_lens, uniforms_time,
                 lens_order, time_order, jittered, cells, counts, scales, lens, has_time,
                 t_open, t_close):
    """Uniform or jittered groups rebuilt from their uniforms, paired by the orders."""
    for q in range(block):
        for j in range(spp):
            k = q * spp + j
            p = first + q
            scratch[0, k] = _stratum(uniforms_pixel[p, j, 0], cells[0, j], counts[0], scales[0], jittered)
            scratch[1, k] = _stratum(uniforms_pixel[p, j, 1], cells[1, j], counts[1], scales[1], jittered)
            if lens:
                i = lens_order[p, j]
                scratch[2, k] = _stratum(uniforms_lens[p, i, 0], cells[2, i], counts[2], scales[2], jittered)
                scratch[3, k] = _stratum(uniforms_lens[p, i, 1], cells[3, i], counts[3], scales[3], jittered)
            scratch[4, k] = t_open
            if has_time:
                i = time_order[p, j]
                u = _stratum(uniforms_time[p, i, 0], cells[4, i], counts[4], scales[4], jittered)
                scratch[4, k] = t_open + u * (t_close - t_open)


@_jit
def fill_owen(first, block, spp, scratch, digits, seeds, lens_order, time_order, lens,
               has_time, t_open, t_close):
    """Owen-scrambled Sobol samples from their digits and seeds, paired by the orders."""
    for q in range(block):
        for j in range(spp):
            k = q * spp + j
            p = first + q
            scratch[0, k] = _owen(digits[j, 0], seeds[p, 0])
            scratch[1, k] = _owen(digits[j, 1], seeds[p, 1])
            if lens:
                i = lens_order[p, j]
                scratch[2, k] = _owen(digits[i, 2], seeds[p, 2])
                scratch[3, k] = _owen(digits[i, 3], seeds[p, 3])
            scratch[4, k] = t_open
            if has_time:
                i = time_order[p, j]
                scratch[4, k] = t_open + _owen(digits[i, 4], seeds[p, 4]) * (t_close - t_open)


@_jit
def fill_streams(first, block, spp, scratch, pixels, key0, key1, jittered, cells, counts,
                  scales, lens, has_time, permute_lens, permute_time, lens_order, time_order,
                  time_u, t_open, t_close):
    """Uniform or jittered groups from the render's Philox streams
    (`raytrace.streams.stream_samples`, number for number): per pixel the purpose-1
    words (time uniforms, Fisher-Yates draws of both padding permutations), then per
    sample the purpose-0 words (pixel and lens uniforms)."""
    for q in range(block):
        p = np.uint64(pixels[first + q])
        if has_time or permute_lens or permute_time:
            for j in range(spp):
                w0, w1, w2, _ = _philox(np.uint64(j), p, _U1, _U0, key0, key1)
                time_u[j] = np.float64(w0) * _WORD
                lens_order[j] = j
                time_order[j] = j
                # keep the draws of step j in the order rows until the shuffle reads them
                lens_order[spp + j] = np.int64((w1 * np.uint64(j + 1)) >> np.uint64(32))
                time_order[spp + j] = np.int64((w2 * np.uint64(j + 1)) >> np.uint64(32))
            for i in range(spp - 1, 0, -1):
                if permute_lens:
                    r = lens_order[spp + i]
                    held = lens_order[r]
                    lens_order[r] = lens_order[i]
                    lens_order[i] = held
                if permute_time:
                    r = time_order[spp + i]
                    held = time_order[r]
                    time_order[r] = time_order[i]
                    time_order[i] = held
        for j in range(spp):
            k = q * spp + j
            w0, w1, w2, w3 = _philox(np.uint64(j), p, _U0, _U0, key0, key1)
            scratch[0, k] = _stratum(np.float64(w0) * _WORD, cells[0, j], counts[0], scales[0], jittered)
            scratch[1, k] = _stratum(np.float64(w1) * _WORD, cells[1, j], counts[1], scales[1], jittered)
            if lens:
                i = lens_order[j] if permute_lens else j
                scratch[2, k] = _stratum(np.float64(w2) * _WORD, cells[2, i], counts[2], scales[2], jittered)
                scratch[3, k] = _stratum(np.float64(w3) * _WORD, cells[3, i], counts[3], scales[3], jittered)
            scratch[4, k] = t_open
            if has_time:
                i = time_order[j] if permute_time else j
                u = _stratum(time_u[j], cells[4, i], counts[4], scales[4], jittered)
                scratch[4, k] = t_open + u * (t_close - t_open)
