"""A minimal thin-lens tracer on a checkerboard plane and rectangles, with exact
pixel integrals where they exist.

``load_scene(name_or_path)``, ``render(scene, sampler, spp, strategy=..., rng=...)``,
``render_samples(...same arguments..., pixels=)`` (the camera samples that render traces),
``reference(scene) -> Reference(image, bound, exact)``.

The names below load their modules on first use (scikit-image's `lazy_loader`), so
``import raytrace`` costs no numpy until something is called; set ``EAGER_IMPORT=1`` to
load everything at once.
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach(
    __name__,
    submodules=["adaptive", "camera", "engine", "exact", "geometry", "renderer", "samples", "scene",
                "vocabulary", "worlds"],
    submod_attrs={
        "_cancel": ["Cancelled", "cancellable"],
        "camera": ["ThinLensCamera"],
        "exact": ["Reference", "reference"],
        "vocabulary": ["DEFAULT_STRATEGY", "ENGINES", "STRATEGIES", "check_strategy"],
        "renderer": ["prefer_compiled", "render", "render_memory", "render_samples"],
        "samples": ["camera_samples", "sample_groups"],
        "scene": ["Scene", "builtin_scenes", "load_scene", "scene_from_dict"],
        "worlds": ["MeshWorld", "checkerboard_mesh", "rectangles_mesh", "shade"],
    },
)
# the public names only: the submodules stay reachable as attributes
__all__ = sorted(name for name in __all__ if name not in
                 {"adaptive", "camera", "engine", "exact", "geometry", "renderer", "samples", "scene",
                  "vocabulary", "worlds"})
