"""An independent brute-force pixel integrator, written for the tests.

It reads scene dicts as docs/scene-format.md describes them and shares no code with
`raytrace`: its own camera basis, thin lens, shutter and ray intersections. Each pixel
is integrated over pixel x lens x shutter by stratified pixel samples (a jittered
side x side grid) with independent uniform lens and time samples; replicates from
independent seeds give the standard error of the mean.

A region of the pixel x lens x shutter measure p that no sample hit leaves a standard
error of 0, so `unseen_share` bounds p: a jittered sample misses a set of measure
p_i within its stratum with probability 1 - N p_i <= exp(-N p_i), so all N samples miss
it with probability at most exp(-N p), below 1e-6 for p above 13.8 / N.
"""

from __future__ import annotations

import math

import numpy as np


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def camera(data):
    """The camera of a scene dict: basis, film window (m), pixels, lens, focus, shutter."""
    cam = data["camera"]
    eye = np.asarray(cam["look_from"], float)
    w = _unit(eye - np.asarray(cam["look_at"], float))
    u = _unit(np.cross(cam.get("up", [0.0, 1.0, 0.0]), w))
    v = np.cross(w, u)
    focal = cam["focal_length_mm"] / 1000.0
    if "f_number" in cam:
        radius = 0.0 if cam["f_number"] == 0 else focal / (2.0 * cam["f_number"])
    else:
        radius = cam.get("aperture_radius_mm", 0.0) / 1000.0
    if "film_distance_mm" in cam:
        d1 = cam["film_distance_mm"] / 1000.0
        d0 = math.inf if d1 == focal else focal * d1 / (d1 - focal)
    else:
        d0 = float(cam["focus_distance_m"])
        d1 = focal if math.isinf(d0) else focal * d0 / (d0 - focal)
    return {"eye": eye, "u": u, "v": v, "w": w, "d0": d0, "d1": d1, "radius": radius,
            "window": [c / 1000.0 for c in cam["film_window_mm"]],
            "columns": cam["resolution"][0], "rows": cam["resolution"][1],
            "square": cam.get("aperture", "disk") == "square",
            "shutter": tuple(cam.get("shutter", (0.0, 0.0)))}


def rays(cam, film_x, film_y, lens, time_u):
    """Origins and directions (N, 3) for film points (m) and unit lens samples (N, 2)."""
    eye, u, v, w, d0, d1 = cam["eye"], cam["u"], cam["v"], cam["w"], cam["d0"], cam["d1"]
    chief = film_x[:, None] * u + film_y[:, None] * v - d1 * w
    if cam["radius"] == 0.0:
        return np.broadcast_to(eye, chief.shape), chief
    if cam["square"]:
        a, b = 2.0 * lens[:, 0] - 1.0, 2.0 * lens[:, 1] - 1.0
    else:                                        # uniform on the disk: sqrt radius, angle
        r, phi = np.sqrt(lens[:, 0]), 2.0 * math.pi * lens[:, 1]
        a, b = r * np.cos(phi), r * np.sin(phi)
    origin = eye + cam["radius"] * (a[:, None] * u + b[:, None] * v)
    if math.isinf(d0):
        return origin, chief
    focus = eye + chief * (d0 / d1)
    return origin, focus - origin


def shade(world, origin, direction, times):
    """Value along each ray: nearest hit at t > 0, else the background."""
    background = world.get("background", 0.0)
    if world["kind"] == "checkerboard":
        n = _unit(world["normal"])
        axis = np.asarray(world["axis"], float)
        a = _unit(axis - n * (axis @ n))
        b = np.cross(n, a)
        o = np.asarray(world["origin"], float)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = ((o - origin) @ n) / (direction @ n)
            x = origin + t[:, None] * direction - o
        alpha, beta = x @ a, x @ b
        hit = np.isfinite(t) & (t > 0)
        extent = float(world.get("half_extent_m", math.inf))
        hit &= (np.abs(alpha) <= extent) & (np.abs(beta) <= extent)
        size = world["check_size_m"]
        with np.errstate(invalid="ignore"):
            parity = (np.floor(alpha / size) + np.floor(beta / size)) % 2
        value = np.where(parity == 0, world["values"][0], world["values"][1])
        return np.where(hit, value, background)
    best = np.full(len(direction), np.inf)
    value = np.full(len(direction), float(background))
    for rect in world["rectangles"]:
        hu, hv = np.asarray(rect["half_u"], float), np.asarray(rect["half_v"], float)
        centre = np.asarray(rect["center"], float) + times[:, None] * np.asarray(
            rect.get("velocity", [0.0, 0.0, 0.0]), float)
        n = np.cross(hu, hv)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.einsum("ij,j->i", centre - origin, n) / (direction @ n)
            x = origin + t[:, None] * direction - centre
            inside = (np.abs(x @ hu) <= hu @ hu) & (np.abs(x @ hv) <= hv @ hv)
            # equal depth to 1e-12 relative is a tie, won by the rectangle listed first
            nearer = inside & (t > 0) & (t < best * (1.0 - 1e-12))
        best = np.where(nearer, t, best)
        value = np.where(nearer, rect["value"], value)
    return value


def unseen_share(side, replicates, miss=1e-6):
    """The largest measure share that all side^2 x replicates samples miss with
    probability above ``miss``."""
    return math.log(1.0 / miss) / (side * side * replicates)


def integrate(data, side=24, replicates=32, seed=0):
    """(mean, standard error) per pixel, (rows, columns), of the box-filtered image."""
    cam = camera(data)
    cols, rows = cam["columns"], cam["rows"]
    xmin, ymin, xmax, ymax = cam["window"]
    dx, dy = (xmax - xmin) / cols, (ymax - ymin) / rows
    col, row = np.meshgrid(np.arange(cols), np.arange(rows))
    col, row = col.ravel(), row.ravel()
    grid = (np.stack(np.meshgrid(np.arange(side), np.arange(side)), -1).reshape(-1, 2))
    t_open, t_close = cam["shutter"]
    estimates = []
    for stream in np.random.SeedSequence(seed).spawn(replicates):
        gen = np.random.default_rng(stream)
        count = len(col) * len(grid)
        jitter = (grid[None] + gen.random((len(col), len(grid), 2))) / side     # in the pixel
        fx = (xmin + (col[:, None] + jitter[..., 0]) * dx).ravel()
        fy = (ymax - (row[:, None] + jitter[..., 1]) * dy).ravel()
        lens = gen.random((count, 2))
        times = t_open + gen.random(count) * (t_close - t_open)
        origin, direction = rays(cam, fx, fy, lens, times)
        values = shade(data["world"], np.ascontiguousarray(origin), direction, times)
        estimates.append(values.reshape(len(col), -1).mean(axis=1))
    estimates = np.array(estimates)
    mean = estimates.mean(axis=0).reshape(rows, cols)
    se = (estimates.std(axis=0, ddof=1) / math.sqrt(replicates)).reshape(rows, cols)
    return mean, se
