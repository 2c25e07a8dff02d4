"""The checkerboard seen from a pinhole: plane coordinates from the eye's foot, and the
maps between the film and the plane (a homography)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Board:
    """The checkerboard in plane coordinates (alpha, beta, in checks) measured from the
    eye's foot on the plane, so that coordinates near the eye stay small and precise (a
    plane passing 1e-16 m from the eye keeps its digits). Check (i, j) covers
    [i - lattice[0], i + 1 - lattice[0]] x [j - lattice[1], j + 1 - lattice[1]], its
    value ``values[(i + j) % 2]`` (swapped from the world's when the lattice moved by an
    odd count); ``k`` = (origin - eye) . normal; ``limits`` the board's edges (alpha
    min, alpha max, beta min, beta max; infinite for an infinite board)."""

    normal: np.ndarray
    axis: np.ndarray
    second: np.ndarray
    check_size_m: float
    values: tuple
    background: float
    k: float
    lattice: tuple
    limits: tuple

    @property
    def finite(self):
        return math.isfinite(self.limits[1])


def local_board(camera, world):
    """The `Board` of ``world`` seen from ``camera``."""
    c = world.check_size_m
    relative = camera.eye - world.origin
    alpha, beta = relative @ world.axis / c, relative @ world.second / c
    shift_a, shift_b = float(np.round(alpha)), float(np.round(beta))
    values = tuple(world.values) if (shift_a + shift_b) % 2 == 0 else tuple(world.values[::-1])
    half = world.half_extent_m / c
    k = float(-(relative @ world.normal))
    # lengths in units of |k|: the image is the same at any scale, and products of four
    # depths can no longer underflow when the plane passes 1e-100 m from the eye
    scale = abs(k) if k != 0.0 else 1.0
    return Board(world.normal, world.axis, world.second, c / scale, values, world.background,
                 k / scale, (alpha - shift_a, beta - shift_b),
                 (-half - alpha, half - alpha, -half - beta, half - beta))


def _film_to_plane(camera, board, film):
    """Film points (..., 2) in metres -> plane coordinates in check units (..., 2)."""
    d = film[..., :1] * camera.u + film[..., 1:2] * camera.v - camera.film_distance_m * camera.w
    t = board.k / (d @ board.normal) / board.check_size_m
    return np.stack([t * (d @ board.axis), t * (d @ board.second)], axis=-1)


def _eye_frame(camera, board):
    """The affine maps of plane coordinates (alpha, beta) to the camera-space components
    (u, v, depth) of the point relative to the eye: three coefficients each."""
    c = board.check_size_m
    rows = []
    for direction, sign in ((camera.u, 1.0), (camera.v, 1.0), (camera.w, -1.0)):
        a, b = sign * c * (board.axis @ direction), sign * c * (board.second @ direction)
        rows += [sign * board.k * (board.normal @ direction), a, b]
    return np.array(rows)


def _plane_to_film(camera, board, ab):
    """Plane coordinates (check units) -> film points in metres."""
    f = _eye_frame(camera, board)
    a, b = ab[..., 0], ab[..., 1]
    depth = f[6] + f[7] * a + f[8] * b
    return camera.film_distance_m * np.stack([f[0] + f[1] * a + f[2] * b,
                                              f[3] + f[4] * a + f[5] * b], axis=-1) / depth[..., None]


def _pixel_polygons(camera):
    """Every pixel as a film-space square (P, 4, 2) in metres, row-major."""
    xmin, _, _, ymax = camera.window_m
    dx, dy = camera.pixel_m
    c, r = np.meshgrid(np.arange(camera.columns), np.arange(camera.rows))
    x0 = (xmin + c * dx).ravel()
    y1 = (ymax - r * dy).ravel()
    corners = np.stack([np.stack([x0, y1 - dy], -1), np.stack([x0 + dx, y1 - dy], -1),
                        np.stack([x0 + dx, y1], -1), np.stack([x0, y1], -1)], axis=1)
    return corners
