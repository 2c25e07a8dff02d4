"""A minimal thin-lens tracer on a checkerboard plane and rectangles, with exact
pixel integrals where they exist.

``load_scene(name_or_path)``, ``render(scene, sampler, spp, strategy=..., rng=...)``,
``render_samples(...same arguments..., pixels=)`` (the camera samples that render traces),
``reference(scene) -> Reference(image, bound, exact)``.
"""

from ._cancel import Cancelled, cancellable
from .camera import ThinLensCamera
from .exact import Reference, reference
from .engine.choice import ENGINES
from .render import STRATEGIES, prefer_compiled, render, render_memory, render_samples
from .samples import camera_samples, sample_groups
from .scene import Scene, builtin_scenes, load_scene, scene_from_dict
from .worlds import MeshWorld, checkerboard_mesh, rectangles_mesh, shade

__all__ = ["Cancelled", "MeshWorld", "Reference", "STRATEGIES", "Scene", "ThinLensCamera",
           "builtin_scenes", "camera_samples", "cancellable",
           "checkerboard_mesh", "load_scene", "prefer_compiled", "rectangles_mesh", "reference", "render",
           "render_memory", "render_samples",
           "sample_groups", "scene_from_dict", "shade"]
