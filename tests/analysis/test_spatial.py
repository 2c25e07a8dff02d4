"""Spatial statistics against brute force and patterns with known answers."""

import math

import numpy as np
import pytest

import samplers
from analysis.spatial import (bond_orientational_order, d_hex, mean_nn_distance, min_distance,
                              pair_correlation)


def torus_distances(p):
    d = np.abs(p[:, None, :] - p[None, :, :])
    d = np.minimum(d, 1 - d)
    i, j = np.triu_indices(len(p), 1)
    return np.hypot(d[i, j, 0], d[i, j, 1])


def test_histogram_pcf_equals_brute_force_counts():
    p = samplers.uniform(300, rng=4)
    r, g = pair_correlation(p, r_max=3.0, bins=12)
    unit = d_hex(300)
    counts = np.histogram(torus_distances(p) / unit, bins=np.linspace(0, 3.0, 13))[0]
    dr = 3.0 / 12 * unit
    expected = 300 * 299 / 2 * math.pi * dr**2 * (2 * np.arange(12) + 1)
    assert np.allclose(g * expected, counts)


@pytest.mark.parametrize("smoothing", [None, 0.1])
def test_poisson_process_gives_one(smoothing):
    r, g = pair_correlation(samplers.uniform(20000, rng=1), bins=25, smoothing=smoothing)
    assert np.all(np.abs(g[r > 0.4] - 1) < 0.06)


def test_poisson_disk_has_a_hole_at_small_radii():
    # torus distances: pairs across the square's edges are not kept apart, so the
    # hole is measured away from them
    p = samplers.poisson(1024, rng=2)
    inner = p[np.all((p > 0.05) & (p < 0.95), axis=1)]
    r, g = pair_correlation(inner, bins=25)
    assert np.all(g[r < 0.3] == 0)


def test_grid_and_white_noise_distances():
    k = 32
    grid = (np.stack(np.meshgrid(np.arange(k), np.arange(k)), -1).reshape(-1, 2) + 0.5) / k
    assert min_distance(grid) == pytest.approx((1 / k) / d_hex(k * k))
    assert min_distance(grid) == pytest.approx(math.sqrt(math.sqrt(3) / 2))
    # Poisson process: mean nearest-neighbour distance 1 / (2 sqrt(density))
    expected = 0.5 * math.sqrt(math.sqrt(3) / 2)
    assert mean_nn_distance(samplers.uniform(20000, rng=3)) == pytest.approx(expected, rel=0.02)


def test_bond_order_of_a_hexagonal_lattice_and_of_noise():
    k, m = 26, 30                       # 1/30 ~ (1/26) sqrt(3)/2: an almost regular lattice
    ii, jj = np.meshgrid(np.arange(k), np.arange(m))
    hexagonal = np.stack([(ii + 0.5 * (jj % 2)) / k, jj / m], -1).reshape(-1, 2)
    psa, global_order, local_order = bond_orientational_order(hexagonal)
    assert psa > 0.99 and local_order > 0.99 and global_order > 0.99
    psa, g, l = bond_orientational_order(samplers.uniform(4000, rng=5))
    assert g < 0.05 and 0.2 < l < 0.5 and 0.2 < psa < 0.5
