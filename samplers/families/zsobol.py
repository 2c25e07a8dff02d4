"""Z-order Sobol (Ahmed and Wonka 2020; pbrt-v4's ZSobolSampler): one Owen-scrambled
Sobol sequence laid over the screen along the Morton curve, so that neighbouring
pixels take neighbouring blocks of it and their errors cancel (blue-noise error)."""

from __future__ import annotations

import itertools

import numpy as np

from .owen import reverse_bits, scramble_reversed
from .qmc import _sobol_direction_numbers
from .._source import CompiledForm
from .._validate import as_generator, check_batch, check_int, check_pixels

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


def _digit_levels(bits):
    """The shift of each base-4 digit, most significant first, and whether a last
    base-2 digit (an odd ``bits``) follows."""
    return list(range(bits - 2, -1, -2)), bits % 2 == 1


_FLAT_PERMUTATIONS4 = _PERMUTATIONS4.ravel()


def _permute_level(index, shift, level, seed):
    """Level ``level``'s digit of ``index``, permuted by a hash of the digits above
    (one of the 24 chosen by the hash's top 32 bits scaled to 24, no division)."""
    higher = index >> _U64(shift + 2)
    digit = (index >> _U64(shift)) & _U64(3)
    hashed = _mix(higher * _U64(0x9E3779B97F4A7C15) ^ _U64(seed) ^ _U64(level))
    choice = ((hashed >> _U64(32)) * _U64(24)) >> _U64(32)
    flat = (choice * _U64(4) + digit).astype(np.intp)
    return _FLAT_PERMUTATIONS4[flat] << _U64(shift)


def _permute_last_bit(index, level, seed):
    flip = _mix((index >> _U64(1)) * _U64(0xD1B54A32D192ED03) ^ _U64(seed) ^ _U64(level)) & _U64(1)
    return (index & _U64(1)) ^ flip


def _above(prefix, samples, shift):
    """The distinct values of (prefix | j) >> shift over the sample indices j < samples,
    (count, k), and for each j the column that holds its value: the digits above a
    low level depend on the pixel and a few sample bits, so each is hashed once."""
    k = max(samples >> shift, 1)
    upper = (prefix >> _U64(shift))[:, None] | np.arange(k, dtype=_U64)[None, :]
    return upper, (np.arange(samples) >> shift) if k > 1 else np.zeros(samples, dtype=np.intp)


def _permute_low_level(prefix, samples, shift, level, seed):
    """`_permute_level` of every (prefix | j), j < samples, as (count, samples), hashing
    each distinct set of higher digits once (the same numbers)."""
    upper, column = _above(prefix, samples, shift + 2)
    hashed = _mix(upper * _U64(0x9E3779B97F4A7C15) ^ _U64(seed) ^ _U64(level))
    choice = (((hashed >> _U64(32)) * _U64(24)) >> _U64(32)).astype(np.intp)
    digit = (np.arange(samples) >> shift) & 3
    return _FLAT_PERMUTATIONS4[choice[:, column] * 4 + digit[None, :]] << _U64(shift)


def _permute_low_last_bit(prefix, samples, level, seed):
    upper, column = _above(prefix, samples, 1)
    flip = _mix(upper * _U64(0xD1B54A32D192ED03) ^ _U64(seed) ^ _U64(level)) & _U64(1)
    return flip[:, column] ^ (np.arange(samples, dtype=_U64) & _U64(1))[None, :]


def permute_digits(index, bits, seed, low_bits=None):
    """``index`` (uint64, ``bits`` significant bits) with each base-4 digit, from the
    most significant, permuted by one of the 24 permutations chosen by a hash of the
    digits above it and the seed (an odd ``bits`` leaves a last base-2 digit, flipped
    by a hashed bit). Aligned blocks of 4^k indices (2 x 4^k for odd ``bits``) map
    onto aligned blocks, so each pixel, whose Morton index sits above its log2 n sample
    bits, keeps a whole block of the sequence, as does every aligned square of pixels.

    With ``low_bits`` = b, ``index`` is (prefixes (count,), samples): the indices
    prefix | j for j < samples = 2^b, prefixes with their low b bits clear; the result
    is the pair (their permuted digits above bit b (count,), below it (count,
    samples)), whose OR is the permuted index, and each level hashes every distinct
    set of digits above it once (far fewer hashes when samples is large)."""
    shifts, last = _digit_levels(bits)
    with np.errstate(over="ignore"):
        if low_bits is None:
            out = np.zeros_like(index)
            for level, shift in enumerate(shifts):
                out |= _permute_level(index, shift, level, seed)
            if last:
                out |= _permute_last_bit(index, len(shifts), seed)
            return out
        prefix, samples = index
        out = np.zeros((prefix.shape[0], samples), dtype=_U64)
        high = np.zeros_like(prefix)
        for level, shift in enumerate(shifts):
            if shift >= low_bits:
                high |= _permute_level(prefix, shift, level, seed)
            else:
                out |= _permute_low_level(prefix, samples, shift, level, seed)
        if last:
            if low_bits == 0:
                high |= _permute_last_bit(prefix, len(shifts), seed)
            else:
                out |= _permute_low_last_bit(prefix, samples, len(shifts), seed)
        return high, out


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
    """Z-order Sobol points as pbrt-v4 builds them: pixel (x, y)'s n samples are the
    block of indices [m n, (m + 1) n) of one Owen-scrambled Sobol sequence, m the
    pixel's Morton index, with the base-4 digits of every index permuted by hashes of
    the digits above them, afresh for every pair of dimensions.

    Every pair of dimensions (2i, 2i + 1) is Sobol's first two dimensions, a (0, 2)-
    sequence, under its own digit permutation and Owen seeds (which decorrelates the
    pairs, like padding). In each pair a pixel's points are an aligned block of the
    sequence, hence a (0, log2 n, 2)-net, and so are the 4 n points of every aligned
    2 x 2 block of pixels, 16 n of every 4 x 4, ...: neighbouring pixels' errors are
    anti-correlated and the error moves to high screen frequencies. Every point is
    uniform (Owen scrambling), so estimates are unbiased. `zsobol_joint` takes all
    dimensions from one sequence instead.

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
    return _z_order_sobol(n, dim, rng, batch, pixels, resolution, joint=False, name="zsobol")


def zsobol_joint(n, dim=2, *, rng=None, batch=None, pixels=None, resolution=None):
    """Z-order Sobol points from one sequence in all dimensions (Ahmed and Wonka's
    single low-discrepancy sequence): as `zsobol`, but one digit permutation of the
    Morton-ordered indices serves every dimension, which are Sobol's first ``dim``.

    A pixel's points are then an aligned block of a ``dim``-dimensional Sobol sequence
    (what per-pixel joint sobol-owen draws, up to a digital shift), and so are those of
    every aligned 2^k x 2^k block of pixels: dimensions (0, 1) form a (0, m, 2)-net in
    each, the other pairs Sobol's (t, m, 2)-nets. `zsobol` pairs independent (0, 2)-
    sequences instead, which at 16 samples a pixel and more integrates the 4D pixel x
    lens space worse than one joint pattern (docs/explain.md measures both).

    Parameters are those of `zsobol`.

    References
    ----------
    .. [1] A. G. M. Ahmed, P. Wonka, "Screen-space blue-noise diffusion of Monte Carlo
       sampling error via hierarchical ordering of pixels", ACM TOG 39(6), 2020.

    Examples
    --------
    >>> p = zsobol_joint(4, 4, rng=0, batch=4, pixels=[[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> cells = (p.reshape(-1, 4)[:, :2] * 4).astype(int)     # dimensions 0 and 1
    >>> len({tuple(c) for c in cells.tolist()})
    16
    """
    return _z_order_sobol(n, dim, rng, batch, pixels, resolution, joint=True, name="zsobol-joint")


def zsobol_plain(n, dim=2, *, rng=None, batch=None, pixels=None, resolution=None):
    """Z-order Sobol in its plain order: `zsobol_joint` without the digit permutations.
    Pixel m (its Morton index) takes the aligned block [m n, (m + 1) n) of one
    Owen-scrambled Sobol sequence in all dimensions, in the sequence's own order.

    Every aligned block of 2^k x 2^k pixels is then an aligned block of 4^k n points of
    the scrambled sequence: dimensions (0, 1) a (0, m, 2)-net in each (tested). The digit
    permutations of pbrt-v4 and Ahmed and Wonka decorrelate neighbouring blocks; this
    variant keeps the sequence's own structure, so neighbouring pixels are as
    complementary as consecutive blocks of one (0, 2)-sequence (docs/explain.md measures
    what that does to the error image).

    Parameters are those of `zsobol`.

    Examples
    --------
    >>> p = zsobol_plain(4, 2, rng=0, batch=4, pixels=[[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> len({tuple(c) for c in (p.reshape(-1, 2) * 4).astype(int).tolist()})
    16
    """
    return _z_order_sobol(n, dim, rng, batch, pixels, resolution, joint=True, name="zsobol-plain",
                          permute=False)


def _z_order_layout(n, count, pixels, resolution, name):
    """(pixels (count, 2), Morton bits a coordinate, log2 n, index bits), checked."""
    if not zsobol_accepts(n):
        raise ValueError(f"n must be a power of two for sampler {name!r}, got {n}")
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
        raise ValueError(f"{name} indexes at most 2^32 samples: resolution {tuple(resolution)} "
                         f"with n = {n} needs {bits} bits")
    return pixels, side_bits, log2n, bits


def _groups(dim, joint):
    """Dimensions that share one digit permutation: all of them, or pairs (pbrt-v4)."""
    return [range(dim)] if joint else [range(d, min(d + 2, dim)) for d in range(0, dim, 2)]


def _z_order_seeds(gen, dim, joint):
    """The image's draws: an Owen seed per dimension, a permutation seed per group."""
    return as_generator(gen).integers(0, 2**32, size=dim + len(_groups(dim, joint)), dtype=np.uint64)


def _z_order_sobol(n, dim, rng, batch, pixels, resolution, *, joint, name, permute=True):
    n, dim, batch = check_int(n, "n"), check_int(dim, "dim"), check_batch(batch)
    points = _z_order_points(n, dim, batch or 1, pixels, resolution, _z_order_seeds(rng, dim, joint),
                             joint=joint, name=name, permute=permute)
    return points if batch else points[0]


def _z_order_points(n, dim, count, pixels, resolution, seeds, *, joint, name, permute):
    """(count, n, dim) Z-order Sobol points from the image's seeds (`_z_order_seeds`)."""
    pixels, side_bits, log2n, bits = _z_order_layout(n, count, pixels, resolution, name)
    groups = _groups(dim, joint)
    morton = _morton(pixels[:, 0].astype(_U64), pixels[:, 1].astype(_U64), side_bits)
    prefix = morton << _U64(log2n)
    # pairs take Sobol's first two dimensions (a (0, 2)-sequence; later Sobol pairs are
    # not), the joint sequence Sobol's first dim
    direction = _sobol_direction_numbers(dim if joint else 2, bits).T        # (bits, .)
    points = np.empty((count, n, dim))
    for group, dims in enumerate(groups):
        # the pixel's block after permuting, and each sample's place in it
        if permute:
            high, low = permute_digits((prefix, n), bits, int(seeds[dim + group]), low_bits=log2n)
            low = low.astype(np.intp)
        else:                          # the plain order: block m, its samples in order
            high, low = prefix, np.broadcast_to(np.arange(n), (count, n))
        for d in dims:
            # Sobol digits: the XOR of the high bits' direction numbers (one per pixel)
            # and of the low bits' (a table of the n sample indices), both bit-reversed
            # for the scramble, which works on reversed digits
            column = direction[:, d if joint else d - dims[0]]
            table = reverse_bits(_sobol_natural(np.arange(n, dtype=_U64), column))
            reversed_digits = reverse_bits(_sobol_natural(high, column))[:, None] ^ table[low]
            scrambled = reverse_bits(scramble_reversed(reversed_digits, seeds[d].astype(np.uint32)))
            # 32-bit digits over 2^32 are at most 1 - 2^-32: below 1 with no clipping
            np.multiply(scrambled, 1.0 / 2.0**32, out=points[..., d])
    return points


def _z_order_form(joint, name):
    """The compiled form: the image's seeds drawn as the sampler draws them, and the
    patterns built per sample by `samplers.families.screen_kernel.zsobol_points` (no table of
    distinct digit sets: a compiled hash per level is cheaper than the lookup)."""
    def draw(gen, count, n, dim):
        return _z_order_seeds(gen, dim, joint)

    def build(seeds, n, dim, count, pixels=None, resolution=None):
        from .screen_kernel import zsobol_points

        pixels, side_bits, log2n, bits = _z_order_layout(n, count, pixels, resolution, name)
        morton = _morton(pixels[:, 0].astype(_U64), pixels[:, 1].astype(_U64), side_bits)
        direction = np.ascontiguousarray(_sobol_direction_numbers(dim if joint else 2, bits).T)
        return zsobol_points(morton, n, log2n, dim, bits, joint, seeds, direction,
                             _FLAT_PERMUTATIONS4)

    return CompiledForm(draw, build, layout="screen")


ZSOBOL_FORM = _z_order_form(False, "zsobol")
ZSOBOL_JOINT_FORM = _z_order_form(True, "zsobol-joint")


def _plain_draw(gen, count, n, dim):
    return _z_order_seeds(gen, dim, True)


def _plain_build(seeds, n, dim, count, pixels=None, resolution=None):
    """The plain order's points from the image's seeds (numpy: no compiled loop yet)."""
    return _z_order_points(n, dim, count, pixels, resolution, seeds, joint=True,
                           name="zsobol-plain", permute=False)


ZSOBOL_PLAIN_FORM = CompiledForm(_plain_draw, _plain_build, layout="screen")
