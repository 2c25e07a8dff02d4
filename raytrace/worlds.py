"""The two analytic worlds and the trimesh-backed mesh world: rays to values."""

from __future__ import annotations

import numpy as np

# Depths equal to this relative tolerance are a tie, won by the rectangle listed first:
# coplanar rectangles then follow the rule whatever the rounding of their own normals.
DEPTH_TIE = 1e-12


def _dot(vector, components):
    """vector . components for 3 components, each an array or a scalar; zero entries
    of ``vector`` cost nothing (axis-aligned planes in camera space use one term)."""
    total = None
    for coefficient, component in zip(vector, components):
        if coefficient != 0.0:
            term = coefficient * component
            total = term if total is None else total + term
    return np.float64(0.0) if total is None else total


def world_in_camera(world, camera):
    """The same world with every point and direction in ``camera``'s coordinates."""
    from dataclasses import replace

    if world.kind == "checkerboard":
        return replace(world, origin=camera.to_camera(world.origin),
                       normal=camera.vector_to_camera(world.normal),
                       axis=camera.vector_to_camera(world.axis),
                       second=camera.vector_to_camera(world.second))
    if world.kind == "rectangles":
        return replace(world, rectangles=tuple(
            replace(r, center=camera.to_camera(r.center), half_u=camera.vector_to_camera(r.half_u),
                    half_v=camera.vector_to_camera(r.half_v),
                    velocity=camera.vector_to_camera(r.velocity) if np.any(r.velocity) else r.velocity)
            for r in world.rectangles
            if not (camera.pinhole and edge_on_through_eye(r, camera.eye, camera.spec.shutter))))
    return world


def edge_on_through_eye(rect, eye, shutter):
    """Whether the rectangle's plane holds ``eye`` whenever the shutter is open (exactly,
    in world coordinates): then no ray from the eye meets it, and camera-space rounding
    must not make it visible."""
    n = np.cross(rect.half_u, rect.half_v)
    if shutter[1] == shutter[0]:
        return (rect.center + shutter[0] * rect.velocity - eye) @ n == 0.0
    return (rect.center - eye) @ n == 0.0 and rect.velocity @ n == 0.0


def shade_checkerboard(world, origins, directions, times=None):
    """Value seen along each ray: the check it hits at t > 0, else the background.

    ``origins`` and ``directions`` are 3 components each (arrays or scalars that
    broadcast, e.g. (3, N) arrays or the lists of `ThinLensCamera.camera_rays`).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (world.origin @ world.normal - _dot(world.normal, origins)) / _dot(world.normal, directions)
        along = (_dot(world.axis, origins) + t * _dot(world.axis, directions)
                 - world.origin @ world.axis)
        across = (_dot(world.second, origins) + t * _dot(world.second, directions)
                  - world.origin @ world.second)
        t, along, across = np.broadcast_arrays(t, along, across)
        hit = np.isfinite(t) & (t > 0)
        if np.isfinite(world.half_extent_m):
            hit &= (np.abs(along) <= world.half_extent_m) & (np.abs(across) <= world.half_extent_m)
        parity = (np.floor(along / world.check_size_m) + np.floor(across / world.check_size_m)) % 2
    value = np.where(parity == 0, world.values[0], world.values[1])
    return np.where(hit, value, world.background)


def rectangle_normal(half_u, half_v):
    """half_u x half_v with components below 1e-14 of its length set to 0, as
    `ThinLensCamera.vector_to_camera` does for vectors: a rectangle whose plane holds the
    eye keeps c . n = 0 in camera space (hit by no ray), not a rounding residue."""
    n = np.cross(half_u, half_v)
    n[np.abs(n) <= 1e-14 * np.linalg.norm(n)] = 0.0
    return n


def rectangle_frame(rect):
    """(n, hu, hv): the normal half_u x half_v and the half-edges scaled by 1 / |h|^2,
    so that (p - c).hu is a hit's local coordinate in [-1, 1]."""
    n = rectangle_normal(rect.half_u, rect.half_v)
    return n, rect.half_u / (rect.half_u @ rect.half_u), rect.half_v / (rect.half_v @ rect.half_v)


def shade_rectangles(world, origins, directions, times=None):
    """Value of the nearest rectangle hit at t > 0 (moving ones at ``times``).

    t = (c.n - o.n) / (d.n), and the hit's local coordinates (o + t d - c).h / |h|^2
    must lie in [-1, 1] for both half-edges h. Components as in `shade_checkerboard`.
    """
    size = np.broadcast(*origins, *directions).shape
    best_t = np.full(size, np.inf)
    value = np.full(size, float(world.background))
    for rect in world.rectangles:
        n, hu, hv = rectangle_frame(rect)
        c_n, c_u, c_v = rect.center @ n, rect.center @ hu, rect.center @ hv
        if times is not None and np.any(rect.velocity):
            c_n = c_n + times * (rect.velocity @ n)
            c_u = c_u + times * (rect.velocity @ hu)
            c_v = c_v + times * (rect.velocity @ hv)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (c_n - _dot(n, origins)) / _dot(n, directions)
            a = _dot(hu, origins) + t * _dot(hu, directions) - c_u
            b = _dot(hv, origins) + t * _dot(hv, directions) - c_v
            # Nearer by more than DEPTH_TIE wins, so at equal depth the one listed first is seen.
            closer = ((t > 0) & (t < best_t * (1.0 - DEPTH_TIE)) & (np.abs(a) <= 1.0)
                      & (np.abs(b) <= 1.0))
        best_t = np.where(closer, t, best_t)
        value = np.where(closer, rect.value, value)
    return value


class MeshWorld:
    """Any ``trimesh.Trimesh`` with one value per face, traced by trimesh's ray queries.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    face_values : array_like, shape (n_faces,)
    background : float
    """

    kind = "mesh"
    moving = False

    def __init__(self, mesh, face_values, background=0.0):
        self.mesh = mesh
        self.face_values = np.asarray(face_values, dtype=np.float64)
        if self.face_values.shape != (len(mesh.faces),):
            raise ValueError(f"face_values must have one value per face ({len(mesh.faces)}), "
                             f"got shape {self.face_values.shape}")
        self.background = float(background)

    def shade(self, origins, directions, times=None):
        """Same component arrays as the analytic worlds: (3, N) or (3, 1), (3, N)."""
        directions = directions.T
        origins = np.broadcast_to(origins.T, directions.shape)
        lengths = np.linalg.norm(directions, axis=1, keepdims=True)
        face = self.mesh.ray.intersects_first(ray_origins=np.ascontiguousarray(origins),
                                              ray_directions=directions / lengths)
        return np.where(face >= 0, self.face_values[np.maximum(face, 0)], self.background)


def shade(world, origins, directions, times=None):
    """Values along rays given as component arrays: origins (3, N) or (3, 1),
    directions (3, N), times (N,) or None; dispatches on the world's kind."""
    if world.kind == "checkerboard":
        return shade_checkerboard(world, origins, directions, times)
    if world.kind == "rectangles":
        return shade_rectangles(world, origins, directions, times)
    return world.shade(origins, directions, times)


def checkerboard_mesh(world):
    """The (finite) checkerboard as a trimesh, two triangles per check, and face values."""
    import trimesh

    if not np.isfinite(world.half_extent_m):
        raise ValueError("only a finite checkerboard (world.half_extent_m) can become a mesh")
    s, e = world.check_size_m, world.half_extent_m
    edges = np.unique(np.concatenate([np.arange(np.floor(-e / s), np.ceil(e / s) + 1) * s]))
    edges = np.clip(edges, -e, e)
    edges = np.unique(edges)
    a, b = np.meshgrid(edges, edges, indexing="ij")
    vertices = world.origin + a[..., None] * world.axis + b[..., None] * world.second
    k = len(edges)
    idx = np.arange(k * k).reshape(k, k)
    quads = np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]], -1).reshape(-1, 4)
    faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    centre_a = (0.5 * (edges[:-1, None] + edges[1:, None]) + 0 * edges[None, :-1]).ravel()
    centre_b = (0 * edges[:-1, None] + 0.5 * (edges[None, :-1] + edges[None, 1:])).ravel()
    parity = (np.floor(centre_a / s) + np.floor(centre_b / s)) % 2
    values = np.where(parity == 0, world.values[0], world.values[1])
    mesh = trimesh.Trimesh(vertices.reshape(-1, 3), faces, process=False)
    return mesh, np.concatenate([values, values])


def rectangles_mesh(world):
    """Static rectangles (at time 0) as a trimesh with face values."""
    import trimesh

    vertices, faces, values = [], [], []
    for index, r in enumerate(world.rectangles):
        corners = [r.center - r.half_u - r.half_v, r.center + r.half_u - r.half_v,
                   r.center + r.half_u + r.half_v, r.center - r.half_u + r.half_v]
        vertices.extend(corners)
        base = 4 * index
        faces.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]])
        values.extend([r.value, r.value])
    return trimesh.Trimesh(np.array(vertices), np.array(faces), process=False), np.array(values)
