"""Z-order Sobol (Ahmed and Wonka 2020; pbrt-v4's ZSobolSampler): one Owen-scrambled
Sobol sequence laid over the screen along the Morton curve, so that neighbouring
pixels take neighbouring blocks of it and their errors cancel (blue-noise error)."""

from __future__ import annotations

import itertools

import numpy as np

from ._owen import nested_uniform_scramble
from ._qmc import _sobol_direction_numbers
from ._validate import ONE_MINUS, as_generator, check_batch, check_int, check_pixels

_U64 = np.uint64
# the 24 permutations of a base-4 digit
_PERMUTATIONS4 = np.array(list(itertools.permutations(range(4))), dtype=np.uint64)


def zsobol_accepts(n):
    return n >= 1 and n & (n - 1) == 0


def _morton(x, y, bits):
    """Interleave the low ``bits`` bits of x and y (x in the even positions)."""
    code = np.zeros(np.shape(x), dtype=_U64)
    for b in range(bits):
        code |= ((x >> _U64(b)) & _U64(1)) << _U64(2 * b)
        code |= ((y >> _U64(b)) & _U64(1)) << _U64(2 * b + 1)
    return code


def _mix(z):
    """SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit hash."""
    z = (z ^ (z >> _U64(30))) * _U64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> _U64(27))) * _U64(0x94D049BB133111EB)
    return z ^ (z >> _U64(31))


def permute_digits(index, bits, seed):
    """``index`` (uint64, ``bits`` significant bits) with each base-4 digit, from the
    most significant, permuted by one of the 24 permutations chosen by a hash of the
    digits above it and the seed (an odd ``bits`` leaves a last base-2 digit, flipped
    by a hashed bit). Aligned blocks of 4^k indices (2 x 4^k for odd ``bits``) map
    onto aligned blocks, so each pixel, whose Morton index sits above its log2 n sample
    bits, keeps a whole block of the sequence, as does every aligned square of pixels."""
    out = np.zeros_like(index)
    with np.errstate(over="ignore"):
        shift = bits - 2
        level = 0
        while shift >= 0:
            higher = index >> _U64(shift + 2)
            digit = (index >> _U64(shift)) & _U64(3)
            choice = _mix(higher * _U64(0x9E3779B97F4A7C15) ^ _U64(seed) ^ _U64(level)) % _U64(24)
            out |= _PERMUTATIONS4[choice.astype(np.intp), digit.astype(np.intp)] << _U64(shift)
            shift -= 2
            level += 1
        if bits % 2:                                   # the last base-2 digit
            higher = index >> _U64(1)
            flip = _mix(higher * _U64(0xD1B54A32D192ED03) ^ _U64(seed) ^ _U64(level)) & _U64(1)
            out |= (index & _U64(1)) ^ flip
    return out


def _sobol_natural(index, direction):
    """Sobol's 32-bit digits of point ``index`` (natural order): XOR of the direction
    numbers of its set bits."""
    out = np.zeros(index.shape, dtype=np.uint32)
    for b in range(direction.shape[0]):
        out ^= np.where(((index >> _U64(b)) & _U64(1)).astype(bool), direction[b], np.uint32(0))
    return out


def _square_tile(count):
    """Pixel coordinates of ``count`` patterns laid row by row on the smallest square
    of side a power of two (what `zsobol` uses without ``pixels``)."""
    side = 1 << max((int(np.ceil(np.sqrt(count))) - 1).bit_length(), 0)
    index = np.arange(count)
    return np.stack([index % side, index // side], axis=1), (side, side)


def zsobol(n, dim=2, *, rng=None, batch=None, pixels=None, resolution=None):
    """Z-order Sobol points: pixel (x, y)'s n samples are the block of indices
    [m n, (m + 1) n) of one Owen-scrambled Sobol sequence, m the pixel's Morton index,
    with the base-4 digits of every index permuted by hashes of the digits above them.

    Every pair of dimensions (2i, 2i + 1) is Sobol's first two dimensions, a (0, 2)-
    sequence, under its own digit permutation and Owen seeds (which decorrelates the
    pairs, like padding). In each pair a pixel's points are an aligned block of the
    sequence, hence a (0, log2 n, 2)-net, and so are the 4 n points of every aligned
    2 x 2 block of pixels, 16 n of every 4 x 4, ...: neighbouring pixels' errors are
    anti-correlated and the error moves to high screen frequencies. Every point is
    uniform (Owen scrambling), so estimates are unbiased.

    Parameters
    ----------
    n : int
        Samples per pixel, a power of two.
    dim : int, optional
    rng : {None, int, SeedSequence, Generator}, optional
        The image's seed: every pixel of one image must be drawn with the same one.
    batch : int, optional
        Number of pixels; ``None`` returns one.
    pixels : array_like of int, shape (batch, 2), optional
        Pixel (column, row) of each pattern; by default the patterns are laid row by row
        on the smallest square of side a power of two.
    resolution : (columns, rows), optional
        The image size (default: enough for ``pixels``); the Morton index uses
        ceil(log2(max(columns, rows))) bits a coordinate, and 2 of those plus log2 n must
        not exceed 32.

    References
    ----------
    .. [1] A. G. M. Ahmed, P. Wonka, "Screen-space blue-noise diffusion of Monte Carlo
       sampling error via hierarchical ordering of pixels", ACM TOG 39(6), 2020.
    .. [2] M. Pharr, W. Jakob, G. Humphreys, "Physically Based Rendering", 4th ed.,
       section 8.7.7 (ZSobolSampler).

    Examples
    --------
    >>> p = zsobol(4, rng=0, batch=4, pixels=[[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> cells = (p.reshape(-1, 2) * 4).astype(int)            # the 2 x 2 block's 16 points
    >>> len({tuple(c) for c in cells.tolist()})
    16
    """
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    if not zsobol_accepts(n):
        raise ValueError(f"n must be a power of two for sampler 'zsobol', got {n}")
    count = batch or 1
    if pixels is None:
        pixels, tile = _square_tile(count)
        resolution = tile if resolution is None else resolution
    pixels = check_pixels(pixels, count)
    if resolution is None:
        resolution = tuple(int(v) + 1 for v in pixels.max(axis=0))
    side_bits = max((max(int(resolution[0]), int(resolution[1])) - 1).bit_length(), 1)
    if np.any(pixels >= 1 << side_bits):
        raise ValueError(f"pixels must lie inside resolution {tuple(resolution)}")
    log2n = n.bit_length() - 1
    bits = 2 * side_bits + log2n
    if bits > 32:
        raise ValueError(f"zsobol indexes at most 2^32 samples: resolution {tuple(resolution)} "
                         f"with n = {n} needs {bits} bits")
    gen = as_generator(rng)
    pairs = (dim + 1) // 2
    seeds = gen.integers(0, 2**32, size=dim + pairs, dtype=np.uint64)
    morton = _morton(pixels[:, 0].astype(_U64), pixels[:, 1].astype(_U64), side_bits)
    index = (morton[:, None] << _U64(log2n)) | np.arange(n, dtype=_U64)[None, :]
    # every pair of dimensions takes Sobol's first two (a (0, 2)-sequence; later Sobol
    # pairs are not), with its own digit permutation and Owen seeds, as pbrt-v4 does
    direction = _sobol_direction_numbers(2, bits).T                     # (bits, 2)
    points = np.empty((count, n, dim))
    for pair in range(pairs):
        permuted = permute_digits(index, bits, int(seeds[dim + pair]))
        for d in range(2 * pair, min(2 * pair + 2, dim)):
            digits = _sobol_natural(permuted, direction[:, d - 2 * pair])
            scrambled = nested_uniform_scramble(digits, seeds[d].astype(np.uint32))
            points[..., d] = np.minimum(scrambled * (1.0 / 2.0**32), ONE_MINUS)
    return points if batch else points[0]
