"""Differential tests: every exact reference against an independent brute-force
integrator (tests/oracle.py), on scenes drawn at random over every key of
docs/scene-format.md, and on the fixed scenes that broke earlier references.

Each pixel must lie within the reference's bound plus 6 standard errors of the
oracle (32 replicates: a Student t tail of about 1e-6 per pixel) plus what a region
every oracle sample missed could change (`oracle.unseen_share` times the value range). Statistical bounds
(the fallback estimate, ``Reference.confidence``) may miss at their stated rate, so
those scenes allow a small count of misses. ``SAMPLAB_SLOW=1`` runs many more
examples with fresh randomness; the default run is derandomized (the same examples
every time), so CI cannot flake.
"""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from raytrace import reference, scene_from_dict

from oracle import integrate, unseen_share

SLOW = bool(os.environ.get("SAMPLAB_SLOW"))
SETTINGS = settings(max_examples=300 if SLOW else 25, deadline=None, derandomize=not SLOW,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

# Coordinates of a physical scene: 0 exactly, or at least 1e-6 in size. Smaller ones
# (hypothesis likes 5e-227) put geometry below double precision, where the tracer, the
# oracle and the references are all decided by rounding; the fixed tests below pin the
# cases a hair from the eye that can still be decided.
finite = st.one_of(st.just(0.0), st.floats(1e-6, 1.0), st.floats(-1.0, -1e-6))
vectors = st.tuples(finite, finite, finite).filter(lambda v: np.linalg.norm(v) > 0.2)


def _orthogonal(a, b):
    """b made orthogonal to a, at b's length."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = b - a * (a @ b) / (a @ a)
    return c * (np.linalg.norm(b) / max(np.linalg.norm(c), 1e-12))


@st.composite
def cameras(draw, lens=True):
    look_from = draw(st.tuples(finite, finite, finite))
    direction = draw(vectors)
    up = draw(vectors)
    if np.linalg.norm(np.cross(up, direction)) < 0.3 * np.linalg.norm(up) * np.linalg.norm(direction):
        up = (direction[1], -direction[0] + 0.5, direction[2] + 0.3)     # not along the view
    focal = draw(st.floats(18.0, 80.0))
    width = draw(st.floats(8.0, 40.0))
    height = width * draw(st.floats(0.5, 1.5))
    shift_x, shift_y = draw(st.floats(-0.4, 0.4)), draw(st.floats(-0.4, 0.4))
    cam = {"look_from": list(look_from),
           "look_at": [p + d for p, d in zip(look_from, direction)],
           "up": list(up), "focal_length_mm": focal,
           "film_window_mm": [width * (shift_x - 0.5), height * (shift_y - 0.5),
                              width * (shift_x + 0.5), height * (shift_y + 0.5)],
           "resolution": [draw(st.integers(2, 7)), draw(st.integers(2, 5))]}
    if draw(st.booleans()):
        cam["focus_distance_m"] = draw(st.one_of(st.just("inf"), st.floats(0.3, 20.0)))
        if cam["focus_distance_m"] != "inf":
            assume(cam["focus_distance_m"] * 1000 > focal * 1.05)
    else:
        cam["film_distance_mm"] = focal * draw(st.floats(1.0, 1.3))
    kind = draw(st.sampled_from(["pinhole", "f_number", "radius"] if lens else ["pinhole"]))
    if kind == "f_number":
        cam["f_number"] = draw(st.floats(1.4, 16.0))
    elif kind == "radius":
        cam["aperture_radius_mm"] = draw(st.floats(0.5, 20.0))
    if kind != "pinhole":
        cam["aperture"] = draw(st.sampled_from(["disk", "square"]))
        cam["disk_map"] = draw(st.sampled_from(["concentric", "polar"]))
    if draw(st.booleans()):
        start = draw(st.floats(-1.0, 1.0))
        cam["shutter"] = [start, start + draw(st.sampled_from([0.0, 0.5, 1.0]))]
    return cam


def _ahead(cam, distance, offset):
    """A point ``distance`` ahead of the camera, moved by ``offset``."""
    eye, at = np.asarray(cam["look_from"]), np.asarray(cam["look_at"])
    view = (at - eye) / np.linalg.norm(at - eye)
    return list(eye + distance * view + np.asarray(offset))


@st.composite
def checkerboards(draw, lens=True):
    cam = draw(cameras(lens))
    world = {"kind": "checkerboard",
             "origin": _ahead(cam, draw(st.floats(0.5, 5.0)), draw(st.tuples(finite, finite, finite))),
             "normal": list(draw(vectors)), "axis": list(draw(vectors)),
             "check_size_m": draw(st.sampled_from([0.003, 0.02, 0.1, 0.3, 1.0])),
             "values": [draw(st.floats(0.0, 1.0)), draw(st.floats(0.0, 1.0))],
             "background": draw(st.floats(0.0, 1.0))}
    if draw(st.booleans()):
        world["half_extent_m"] = draw(st.floats(0.05, 40.0))
    assume(np.linalg.norm(np.cross(world["normal"], world["axis"])) > 0.1)
    return {"camera": cam, "world": world}


@st.composite
def rectangle_worlds(draw, lens=True):
    cam = draw(cameras(lens))
    eye, at = np.asarray(cam["look_from"]), np.asarray(cam["look_at"])
    w = (eye - at) / np.linalg.norm(eye - at)
    u = np.cross(cam["up"], w)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    rects = []
    for _ in range(draw(st.integers(1, 4))):
        if draw(st.booleans()):                 # fronto-parallel, edges along u and v
            hu, hv = u * draw(st.floats(0.02, 0.8)), v * draw(st.floats(0.02, 0.8))
        else:
            hu = np.asarray(draw(vectors)) * draw(st.floats(0.05, 0.8))
            hv = _orthogonal(hu, draw(vectors)) * draw(st.sampled_from([1e-5, 0.1, 0.5, 1.0]))
        assume(np.linalg.norm(hv) > 0)
        distance = draw(st.sampled_from([-1.0, 0.3, 1.0, 2.0, 4.0]))   # some behind the camera
        spread = 0.3 * max(abs(distance), 0.3)          # mostly in view, sometimes not
        rect = {"center": _ahead(cam, distance, spread * np.asarray(draw(st.tuples(finite, finite, finite)))),
                "half_u": list(hu), "half_v": list(hv), "value": draw(st.floats(0.0, 1.0))}
        motion = draw(st.sampled_from(["still", "film", "any"]))
        if motion == "film":
            rect["velocity"] = list(draw(st.floats(-0.3, 0.3)) * u + draw(st.floats(-0.3, 0.3)) * v)
        elif motion == "any":
            rect["velocity"] = list(0.3 * np.asarray(draw(vectors)))
        rects.append(rect)
    return {"camera": cam, "world": {"kind": "rectangles", "background": draw(st.floats(0.0, 1.0)),
                                     "rectangles": rects}}


def _edge_on(data):
    """Whether a rectangle's plane passes within rounding of a pinhole: whether a ray
    meets it is then decided by the last bit of a dot product, differently in the tracer,
    the references and the oracle (the exact case, 0 to the bit, is a fixed test)."""
    cam = data["camera"]
    if cam.get("f_number", 0) or cam.get("aperture_radius_mm", 0) or data["world"]["kind"] != "rectangles":
        return False
    eye = np.asarray(cam["look_from"], float)
    for rect in data["world"]["rectangles"]:
        n = np.cross(rect["half_u"], rect["half_v"])
        offset = np.asarray(rect["center"], float) - eye
        if abs(offset @ n) <= 1e-9 * np.linalg.norm(offset) * np.linalg.norm(n):
            return True
    return False


def check_within_bound(data, side=24, replicates=32):
    """The reference of ``data`` against the oracle; returns the reference."""
    try:
        scene = scene_from_dict(data)
    except ValueError:
        assume(False)
    if _edge_on(data):
        assume(False)
    ref = reference(scene)
    mean, se = integrate(data, side, replicates)
    world = data["world"]
    values = [world.get("background", 0.0)] + (
        list(world["values"]) if world["kind"] == "checkerboard"
        else [r["value"] for r in world["rectangles"]])
    slack = 6.0 * se + (max(values) - min(values)) * unseen_share(side, replicates) + 1e-9
    misses = np.abs(ref.image - mean) > ref.bound + slack
    if ref.confidence is None:
        assert not misses.any(), _report(ref, mean, se, misses)
    else:
        # a statistical bound may miss at its stated rate: allow that many and one
        allowed = 1 + math.ceil(3 * (1 - ref.confidence) * misses.size)
        assert misses.sum() <= allowed, _report(ref, mean, se, misses)
    return ref


def _report(ref, mean, se, misses):
    rows, cols = np.nonzero(misses)
    where = [(int(r), int(c), float(ref.image[r, c]), float(mean[r, c]), float(ref.bound[r, c]),
              float(se[r, c])) for r, c in zip(rows[:5], cols[:5])]
    return f"{ref.method}: {misses.sum()} pixels outside bound + 6 SE (row, col, ref, oracle, bound, SE): {where}"


@SETTINGS
@given(checkerboards(lens=False))
def test_pinhole_checkerboards_hold_their_bounds(data):
    ref = check_within_bound(data)
    assert ref.method == ("exact-checkerboard" if ref.exact else "bounded-checkerboard")
    if "half_extent_m" in data["world"]:
        # a finite pinhole board is exact (but for a band of rounding width when the
        # plane passes within 1e-100 checks of the eye)
        assert ref.exact or ref.max_bound <= 1e-90


@pytest.mark.slow
@SETTINGS
@given(checkerboards())
def test_checkerboards_through_any_lens_hold_their_bounds(data):
    check_within_bound(data)


@pytest.mark.slow
@SETTINGS
@given(rectangle_worlds(lens=False))
def test_pinhole_rectangles_are_exact_and_hold(data):
    ref = check_within_bound(data)
    still = all(not any(r.get("velocity", [0, 0, 0])) for r in data["world"]["rectangles"])
    shutter = data["camera"].get("shutter", [0, 0])
    if still or shutter[0] == shutter[1]:
        assert ref.exact, ref.method          # any orientation, behind-camera corners too


@SETTINGS
@given(rectangle_worlds())
def test_rectangles_through_any_lens_and_shutter_hold_their_bounds(data):
    check_within_bound(data)


# ---------------------------------------------------------------- fixed examples

PINHOLE = {"look_from": [0, 0, 0], "look_at": [0, 0, -1], "focal_length_mm": 35.0,
           "film_window_mm": [-8, -6, 8, 6], "resolution": [8, 6], "focus_distance_m": "inf"}


def test_a_tilted_finite_board_is_exact():
    """Issue 14's board: the old route gave 0.5 everywhere with bound 0.459."""
    data = {"camera": dict(PINHOLE), "world": {
        "kind": "checkerboard", "origin": [0, 0, -2], "normal": [0, 0.5, 0.866],
        "axis": [1, 0, 0], "check_size_m": 0.1, "values": [1.0, 0.0], "background": 3.0,
        "half_extent_m": 0.3}}
    ref = check_within_bound(data)
    assert ref.exact and ref.image.max() == pytest.approx(3.0) and ref.image.min() < 0.5


@pytest.mark.parametrize("extent", [1.1, 30.0])
def test_ground_boards_with_the_horizon_in_view_are_exact(extent):
    data = {"camera": {**PINHOLE, "look_from": [0, 1, 0], "look_at": [0, 0.8, -4],
                       "film_window_mm": [-18, -12, 18, 12], "resolution": [8, 6]},
            "world": {"kind": "checkerboard", "origin": [0, 0, 0], "normal": [0, 1, 0],
                      "axis": [1, 0, 0], "check_size_m": 0.25, "values": [1.0, 0.0],
                      "background": 0.5, "half_extent_m": extent}}
    ref = check_within_bound(data)
    assert ref.exact


def test_a_board_with_corners_behind_the_camera_is_exact():
    data = {"camera": dict(PINHOLE), "world": {
        "kind": "checkerboard", "origin": [0, -0.3, 0], "normal": [0, 1, 0.2],
        "axis": [1, 0, 0], "check_size_m": 0.2, "values": [0.9, 0.1], "background": 0.4,
        "half_extent_m": 3.0}}
    ref = check_within_bound(data)
    assert ref.exact


def test_a_bright_sliver_cannot_vanish():
    """A tilted rectangle 4 micrometres tall, value 1000: the old estimate missed it in
    every scramble and reported 0 with bound 0."""
    camera = {**PINHOLE, "film_window_mm": [-8, -1, 8, 1], "resolution": [4, 2]}
    data = {"camera": camera, "world": {"kind": "rectangles", "background": 0.0,
            "rectangles": [{"center": [0.01, 0.013, -2.0], "half_u": [0.3, 0.0, 0.05],
                            "half_v": [0.0, 2e-6, 0.0], "value": 1000.0}]}}
    ref = check_within_bound(data, side=128)
    assert ref.exact and ref.image.max() > 0.01


def test_a_bright_sliver_through_a_lens_keeps_an_honest_bound():
    data = {"camera": {**PINHOLE, "f_number": 2.0, "focus_distance_m": 1.5},
            "world": {"kind": "rectangles", "background": 0.0,
                      "rectangles": [{"center": [0.01, 0.013, -2.0], "half_u": [0.3, 0.0, 0.05],
                                      "half_v": [0.0, 2e-6, 0.0], "value": 1000.0}]}}
    ref = check_within_bound(data, side=32)
    assert not ref.exact and ref.confidence is not None


def test_film_motion_with_a_rounding_depth_component_stays_exact():
    """velocity . w of 1e-18 (a rotated camera) must not leave the exact route."""
    angle = 0.3
    view = [math.sin(angle), 0.0, -math.cos(angle)]
    data = {"camera": {**PINHOLE, "look_at": view, "shutter": [0.0, 1.0]},
            "world": {"kind": "rectangles", "background": 0.2, "rectangles": [{
                "center": [2 * view[0], 0.0, 2 * view[2]],
                "half_u": [0.3 * math.cos(angle), 0.0, 0.3 * math.sin(angle)],
                "half_v": [0.0, 0.2, 0.0], "value": 0.9,
                "velocity": [0.2 * math.cos(angle), 0.05, 0.2 * math.sin(angle)]}]}}
    ref = check_within_bound(data)
    assert ref.method == "exact-moving-rectangles" and ref.exact


@pytest.mark.parametrize("normal, origin, axis, extent", [
    ([1.86211235417081e-16, 1.0, 0.0], [1.0, 0.0, 0.0], [0, 0, 1], None),   # 1e-16 m away
    ([0.0, 1.0, 2.225073858507e-311], [0.0, 0.0, 1.0], [0, 0, 1], None),     # subnormal tilt
    ([0.0, 1.5546735993802262e-112, 1.0], [0.0, 1.0, 1.0], [0, 1, 0], None),
    ([0.0, 1.0, 1e-20], [0.1, 0.0, 1.0], [0, 0, 1], 0.8),
    ([0.0, 1.0, 0.0], [0.0, 0.25, 1.0], [0, 0, 1], 1.0),                    # near edge at depth 0
    ([0.0, 1.0, 0.0], [0.0, 1e-100, 1.0], [-1.0, 0.0, 1e-100], None),       # foot 1e-98 from an edge
    ([1.0, 0.0, 1e-15], [0.0, 0.7071067811865475, 0.7071067811865475], [0, 1, 1], None),
])
def test_planes_through_or_beside_the_eye(normal, origin, axis, extent):
    """Found by SAMPLAB_SLOW runs: a plane a hair from the eye is seen edge-on, half the
    film on the check at the eye's foot; a board whose near edge is at depth 0."""
    world = {"kind": "checkerboard", "origin": origin, "normal": normal, "axis": axis,
             "check_size_m": 0.3, "values": [0.2, 0.9], "background": 0.5}
    if extent is not None:
        world["half_extent_m"] = extent
    camera = {"look_from": [0.0, 0.0, 0.0], "look_at": [0.0, 0.0, 1.0], "up": [1.0, 0.0, 0.0],
              "focal_length_mm": 18.0, "film_window_mm": [-4.0, -4.0, 4.0, 4.0],
              "resolution": [3, 2], "film_distance_mm": 18.0}
    ref = check_within_bound({"camera": camera, "world": world})
    assert ref.confidence is None
    if normal != [0.0, 1.0, 0.0] or origin[1] != 1e-100:
        assert ref.max_bound <= 1e-12
    # (the foot 1e-100 m from a check edge, as far as the plane: the limit cannot say
    # which side a ray lands on, and its bound says so)


def test_coplanar_rectangles_follow_the_listing_order_in_every_engine_and_route():
    """Found by SAMPLAB_SLOW: two coplanar rectangles whose normals round differently
    gave the renderer (numpy and numba) the one listed second, the reference the first."""
    from raytrace import render

    def rect(centre, half_u, half_v, value):
        return {"center": centre, "half_u": half_u, "half_v": half_v, "value": value}

    data = {"camera": {"look_from": [0, 0, 0], "look_at": [0, 0, 1], "up": [0, 0.5, 1.3],
                       "focal_length_mm": 18.0, "film_window_mm": [-4, -4, 4, 4],
                       "resolution": [2, 2], "film_distance_mm": 18.0},
            "world": {"kind": "rectangles", "background": 0.0, "rectangles": [
                rect([0, 0, 0.3], [-0.5, 0, 0], [0, 0.5, 0], 1.0),
                rect([0, 0, 0.3], [-0.75, 0, 0], [0, 0.34765625, 0], 0.0)]}}
    ref = check_within_bound(data)
    assert ref.exact and np.all(ref.image == 1.0)
    scene = scene_from_dict(data)
    for engine in ("numpy", "numba"):
        assert np.all(render(scene, "jittered", 4, rng=0, engine=engine) == 1.0), engine
    tilted = {**data, "world": {**data["world"], "rectangles": [
        rect([0, 0, 0.3], [-0.5, 0, 0.01], [0, 0.5, 0], 1.0),
        rect([0, 0, 0.3], [-0.75, 0, 0.015], [0, 0.34765625, 0], 0.0)]}}
    ref = check_within_bound(tilted)
    assert ref.method == "exact-rectangles-polygon" and np.all(ref.image == 1.0)


def test_a_rectangle_in_a_plane_through_the_eye_is_seen_by_no_ray():
    """Found by SAMPLAB_SLOW: the cross product of the camera-space half-edges left a
    1e-17 residue, so the tracers and the polygon route saw it in half the film."""
    from raytrace import render

    data = {"camera": {"look_from": [0, 0, 0], "look_at": [0, 1, 1], "up": [1, 0.5, 1.3],
                       "focal_length_mm": 18.0, "film_window_mm": [-4, -4, 4, 4],
                       "resolution": [2, 2], "film_distance_mm": 18.0},
            "world": {"kind": "rectangles", "background": 1.0, "rectangles": [{
                "center": [0.0, 0.21213203435596423, 0.21213203435596423],
                "half_u": [0.0, 0.0, 0.5], "half_v": [0.0, 0.5590169943749475, 0.0],
                "value": 0.0}]}}
    tilted = {**data, "camera": {**data["camera"], "look_at": [0, 1, 0], "up": [1, 0, 1]},
              "world": {**data["world"], "rectangles": [{
                  "center": [0.0, 0.3, 0.09], "half_u": [0.0, 0.0, -0.5],
                  "half_v": [0.0, 0.5, 0.0], "value": 0.0}]}}
    for case in (data, tilted):
        ref = reference(scene_from_dict(case))
        assert ref.exact and np.all(ref.image == 1.0)
        assert np.all(integrate(case, 8, 4)[0] == 1.0)           # the oracle agrees
        for engine in ("numpy", "numba"):
            image = render(scene_from_dict(case), "jittered", 16, rng=0, engine=engine)
            assert np.all(image == 1.0), engine
