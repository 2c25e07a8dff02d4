"""Scene files: TOML read with the standard ``tomllib``, validated key by key."""

from __future__ import annotations

import difflib
import math
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

SCENE_DIR = Path(__file__).with_name("scenes")
APERTURES = ("disk", "square")
DISK_MAPS = ("concentric", "polar")


@dataclass(frozen=True)
class CameraSpec:
    """The camera as written in the scene file, in its units (m, mm)."""

    look_from: tuple[float, float, float]
    look_at: tuple[float, float, float]
    up: tuple[float, float, float]
    focal_length_mm: float
    film_window_mm: tuple[float, float, float, float]
    resolution: tuple[int, int]                 # columns, rows
    aperture_radius_mm: float                   # 0: pinhole
    focus_distance_m: float                     # d0, may be inf
    film_distance_mm: float                     # d1
    aperture: str = "disk"
    disk_map: str = "concentric"
    shutter: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Checkerboard:
    """A two-sided plane of checks; cell (i, j) takes values[(i + j) % 2]."""

    origin: np.ndarray
    normal: np.ndarray           # unit
    axis: np.ndarray             # unit, in the plane
    second: np.ndarray           # normal x axis
    check_size_m: float
    values: tuple[float, float]
    background: float
    half_extent_m: float = math.inf

    kind = "checkerboard"
    moving = False


@dataclass(frozen=True)
class Rectangle:
    center: np.ndarray
    half_u: np.ndarray
    half_v: np.ndarray
    value: float
    velocity: np.ndarray         # metres per unit time


@dataclass(frozen=True)
class RectangleWorld:
    rectangles: tuple[Rectangle, ...]
    background: float

    kind = "rectangles"

    @property
    def moving(self) -> bool:
        return any(np.any(r.velocity != 0) for r in self.rectangles)


@dataclass(frozen=True)
class Scene:
    name: str
    camera: CameraSpec
    world: object
    source: str = field(default="", compare=False)


# ---------------------------------------------------------------- validation

class _Reader:
    """Typed access to one TOML table; every error names the full key."""

    def __init__(self, table, prefix):
        if not isinstance(table, dict):
            raise ValueError(f"{prefix or 'scene'} must be a table")
        self.table, self.prefix, self.used = table, prefix, set()

    def key(self, name):
        return f"{self.prefix}.{name}" if self.prefix else name

    def has(self, name):
        self.used.add(name)
        return name in self.table

    def raw(self, name, default=KeyError):
        self.used.add(name)
        if name not in self.table:
            if default is KeyError:
                # a misspelling is the likelier mistake: name it before the missing key
                close = difflib.get_close_matches(name, [k for k in self.table if isinstance(k, str)],
                                                  n=1, cutoff=0.75)
                if close:
                    raise ValueError(f"{self.key(close[0])}: unknown key; did you mean {name}?")
                raise ValueError(f"{self.key(name)} is required")
            return default
        return self.table[name]

    def number(self, name, default=KeyError, *, allow_inf=False, minimum=None, above=None):
        value = self.raw(name, default)
        if value is default and default is not KeyError:
            return default
        if isinstance(value, str) and allow_inf and value.strip().lower() in ("inf", "infinity"):
            value = math.inf
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f"{self.key(name)} must be a number, got {value!r}")
        value = float(value)
        if math.isnan(value) or (math.isinf(value) and not allow_inf):
            raise ValueError(f"{self.key(name)} must be a finite number, got {value}")
        if minimum is not None and value < minimum:
            raise ValueError(f"{self.key(name)} must be >= {minimum}, got {value}")
        if above is not None and value <= above:
            raise ValueError(f"{self.key(name)} must be > {above}, got {value}")
        return value

    def vector(self, name, length, default=KeyError):
        value = self.raw(name, default)
        if value is default and default is not KeyError:
            return default
        if not isinstance(value, list) or len(value) != length or any(
                isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
            raise ValueError(f"{self.key(name)} must be a list of {length} numbers, got {value!r}")
        out = tuple(float(v) for v in value)
        if not all(math.isfinite(v) for v in out):
            raise ValueError(f"{self.key(name)} must hold finite numbers, got {value!r}")
        return out

    def choice(self, name, options, default):
        value = self.raw(name, default)
        if value not in options:
            raise ValueError(f"{self.key(name)} must be one of {list(options)}, got {value!r}")
        return value

    def finish(self):
        unknown = sorted(set(self.table) - self.used)
        if unknown:
            close = difflib.get_close_matches(unknown[0], sorted(self.used), n=1, cutoff=0.6)
            hint = f"did you mean {close[0]}? " if close else ""
            raise ValueError(f"{self.key(unknown[0])}: unknown key; {hint}valid keys here: "
                             f"{', '.join(sorted(self.used))}")


def _unit(vector, key):
    vector = np.asarray(vector, dtype=np.float64)
    length = np.linalg.norm(vector)
    if length == 0:
        raise ValueError(f"{key} must not be the zero vector")
    return vector / length


def _camera(table) -> CameraSpec:
    r = _Reader(table, "camera")
    look_from = r.vector("look_from", 3)
    look_at = r.vector("look_at", 3)
    up = r.vector("up", 3, (0.0, 1.0, 0.0))
    focal = r.number("focal_length_mm", above=0.0)
    window = r.vector("film_window_mm", 4)
    if not (window[2] > window[0] and window[3] > window[1]):
        raise ValueError(f"camera.film_window_mm must be [xmin, ymin, xmax, ymax] with "
                         f"xmax > xmin and ymax > ymin, got {np.asarray(window, dtype=float).tolist()}")
    res = _resolution(r.raw("resolution"))
    radius = _aperture_radius(r, focal)
    d0, d1 = _focus(r, focal)
    aperture = r.choice("aperture", APERTURES, "disk")
    disk_map = r.choice("disk_map", DISK_MAPS, "concentric")
    shutter = r.vector("shutter", 2, (0.0, 0.0))
    if shutter[1] < shutter[0]:
        raise ValueError(f"camera.shutter must be [open, close] with close >= open, got {np.asarray(shutter, dtype=float).tolist()}")
    r.finish()
    _check_view(look_from, look_at, up)
    return CameraSpec(look_from, look_at, up, focal, window, res, radius, d0, d1,
                      aperture, disk_map, shutter)


def _resolution(res):
    if (not isinstance(res, list) or len(res) != 2
            or any(isinstance(v, bool) or not isinstance(v, int) or v < 1 for v in res)):
        raise ValueError(f"camera.resolution must be [columns, rows] of positive integers, got {res!r}")
    return res[0], res[1]


def _aperture_radius(r, focal):
    """The lens radius in mm, from f_number or aperture_radius_mm (not both)."""
    if r.has("f_number") and r.has("aperture_radius_mm"):
        raise ValueError("camera: give f_number or aperture_radius_mm, not both")
    if r.has("f_number"):
        n = r.number("f_number", minimum=0.0)
        return 0.0 if n == 0 else focal / (2.0 * n)
    return r.number("aperture_radius_mm", 0.0, minimum=0.0)


def _focus(r, focal):
    """(focus distance d0 in m, film distance d1 in mm), from either (not both)."""
    if r.has("focus_distance_m") and r.has("film_distance_mm"):
        raise ValueError("camera: give focus_distance_m or film_distance_mm, not both")
    if r.has("film_distance_mm"):
        d1 = r.number("film_distance_mm", above=0.0)
        if d1 < focal:
            raise ValueError(f"camera.film_distance_mm must be >= focal_length_mm = {focal} "
                             f"(a film nearer than F focuses nothing in front), got {d1}")
        return (math.inf if d1 == focal else focal * d1 / (d1 - focal) / 1000.0), d1
    if r.has("focus_distance_m"):
        d0 = r.number("focus_distance_m", allow_inf=True, above=0.0)
        if d0 * 1000.0 <= focal:
            raise ValueError(f"camera.focus_distance_m must exceed the focal length "
                             f"{focal / 1000} m (d1 = F d0 / (d0 - F) would be infinite or "
                             f"negative), got {d0}")
        return d0, (focal if math.isinf(d0) else focal * d0 * 1000.0 / (d0 * 1000.0 - focal))
    raise ValueError("camera.focus_distance_m or camera.film_distance_mm is required "
                     "(focus_distance_m = \"inf\" for a pinhole at the focal length)")


def _check_view(look_from, look_at, up):
    eye, target = np.array(look_from), np.array(look_at)
    if np.allclose(eye, target):
        raise ValueError("camera.look_at must differ from camera.look_from")
    w = (eye - target) / np.linalg.norm(eye - target)
    if np.linalg.norm(np.cross(up, w)) < 1e-12:
        raise ValueError("camera.up must not be parallel to the view direction")


def _checkerboard(r: _Reader) -> Checkerboard:
    origin = np.array(r.vector("origin", 3))
    normal = _unit(r.vector("normal", 3), "world.normal")
    axis = np.array(r.vector("axis", 3))
    axis = axis - normal * (axis @ normal)           # Gram-Schmidt: keep it in the plane
    if np.linalg.norm(axis) < 1e-9:
        raise ValueError("world.axis must not be parallel to world.normal")
    axis = axis / np.linalg.norm(axis)
    size = r.number("check_size_m", above=0.0)
    values = r.vector("values", 2)
    background = r.number("background", 0.0)
    extent = r.number("half_extent_m", math.inf, allow_inf=True, above=0.0)
    return Checkerboard(origin, normal, axis, np.cross(normal, axis), size, values, background,
                        extent)


def _rectangles(r: _Reader) -> RectangleWorld:
    background = r.number("background", 0.0)
    items = r.raw("rectangles")
    if not isinstance(items, list) or not items:
        raise ValueError("world.rectangles must be a non-empty list of tables ([[world.rectangles]])")
    rects = []
    for index, item in enumerate(items):
        q = _Reader(item, f"world.rectangles[{index}]")
        center = np.array(q.vector("center", 3))
        hu, hv = np.array(q.vector("half_u", 3)), np.array(q.vector("half_v", 3))
        if np.linalg.norm(hu) == 0 or np.linalg.norm(hv) == 0:
            raise ValueError(f"{q.prefix}: half_u and half_v must be non-zero")
        if abs(hu @ hv) > 1e-9 * np.linalg.norm(hu) * np.linalg.norm(hv):
            raise ValueError(f"{q.prefix}: half_u and half_v must be orthogonal, got {np.asarray(hu, dtype=float).tolist()} "
                             f"and {np.asarray(hv, dtype=float).tolist()}")
        value = q.number("value")
        velocity = np.array(q.vector("velocity", 3, (0.0, 0.0, 0.0)))
        q.finish()
        rects.append(Rectangle(center, hu, hv, value, velocity))
    return RectangleWorld(tuple(rects), background)


def scene_from_dict(data, source="") -> Scene:
    """Validate a parsed scene table; ValueError names the first bad key."""
    top = _Reader(data, "")
    name = top.raw("name", "")
    if not isinstance(name, str):
        raise ValueError(f"name must be a string, got {name!r}")
    camera = _camera(top.raw("camera"))
    w = _Reader(top.raw("world"), "world")
    kind = w.choice("kind", ("checkerboard", "rectangles"), KeyError)
    world = _checkerboard(w) if kind == "checkerboard" else _rectangles(w)
    w.finish()
    top.finish()
    return Scene(name or Path(source).stem, camera, world, source)


def variant(name, **camera) -> Scene:
    """A built-in scene with some camera keys replaced (``resolution=[256, 256]``).

    Examples
    --------
    >>> variant("rect-focus", resolution=[8, 4]).camera.resolution
    (8, 4)
    """
    path = SCENE_DIR / f"{name}.toml"
    if not path.exists():
        raise ValueError(f"unknown scene {name!r}; built-in scenes: {', '.join(builtin_scenes())}")
    data = tomllib.loads(path.read_text())
    data["camera"].update(camera)
    return scene_from_dict(data, str(path))


def builtin_scenes() -> list[str]:
    """Names of the scenes shipped in ``raytrace/scenes``."""
    return sorted(p.stem for p in SCENE_DIR.glob("*.toml"))


def load_scene(name_or_path) -> Scene:
    """A built-in scene by name (see `builtin_scenes`) or a TOML file by path.

    Examples
    --------
    >>> load_scene("rect-focus").camera.resolution
    (48, 32)
    """
    if isinstance(name_or_path, Scene):
        return name_or_path
    text = os.fspath(name_or_path)
    path = Path(text)
    if not path.suffix and (SCENE_DIR / f"{text}.toml").exists():
        path = SCENE_DIR / f"{text}.toml"
    if not path.exists():
        close = difflib.get_close_matches(text, builtin_scenes(), n=1, cutoff=0.6)
        hint = f"did you mean {close[0]}? " if close else ""
        raise ValueError(f"unknown scene {text!r}: not a file, and not a built-in scene; "
                         f"{hint}built-in: {', '.join(builtin_scenes())}")
    if path.is_dir():
        raise ValueError(f"scene {text!r} is a folder; give a scene file (TOML) or a built-in "
                         f"scene ({', '.join(builtin_scenes())})")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        # a bare "'utf-8' codec can't decode byte 0xd0" named neither the file nor the cause
        raise ValueError(f"scene {text!r} is not a UTF-8 text file; a scene file is TOML "
                         "text (docs/scene-format.md)") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    try:
        return scene_from_dict(data, str(path))
    except ValueError as exc:
        raise ValueError(f"{path.name}: {exc}") from None
