"""``samplab scenes``, ``samplab render`` and ``samplab reference``."""

from __future__ import annotations

import time

import lazy_loader

import analysis
import raytrace

from .._io import atomic_path, dumps
from ._options import (add_engine, add_format, add_progress, add_samplers, add_scene, add_seed,
                       add_spp, add_strategy, check_suffix, chosen_samplers, chosen_scene,
                       deprecated, print_report, strategies, tell_written)

# `samplab --help` loads no numpy: samplers on first use, as analysis and raytrace
samplers = lazy_loader.load("samplers")

# bytes a pixel costs, about twice what was measured (peak RSS): a 20000 x 20000 PNG
# render peaked at 6.8 GB (17 bytes a pixel); the checker-pinhole reference at 210 MB
# for 256 x 256 and 389 MB for 512 x 512 (0.9 KB a pixel)
RENDER_BYTES, REFERENCE_BYTES = 32, 2048


def add_commands(commands):
    scenes = commands.add_parser("scenes", help="list the built-in scenes, or print one's file")
    scenes.add_argument("--show", metavar="NAME", default=None,
                        help="print the built-in scene's TOML file, ready to save and edit "
                        "(samplab scenes --show rect-defocus > my-scene.toml)")
    add_format(scenes, "text")
    scenes.set_defaults(run=run_scenes)

    ren = commands.add_parser("render", help="render a scene to PNG or .npy")
    add_scene(ren)
    add_samplers(ren, "jittered")
    deprecated(ren, "--sampler", "--samplers", "samplers")
    add_spp(ren)
    add_strategy(ren)
    add_seed(ren)
    add_engine(ren)
    ren.add_argument("--scale", type=int, default=None,
                     help="PNG pixels per rendered pixel, nearest neighbour (default: enough "
                     "for a picture at least 384 pixels wide)")
    ren.add_argument("-o", "--output", required=True, help="out.png (clipped to [0, 1]) or out.npy")
    ren.set_defaults(run=run_render)

    ref = commands.add_parser("reference", help="exact (or bounded) reference image")
    add_scene(ref, workers=False)
    add_progress(ref)
    ref.add_argument("-o", "--output", required=True, help="ref.npy")
    ref.add_argument("--bound", default=None, help="also write the per-pixel bound (.npy)")
    ref.set_defaults(run=run_reference)


def run_scenes(args):
    if args.show is not None:
        print(builtin_scene_text(args.show), end="")
        return 0
    print_report(analysis.listings.scene_listing(), args.format)
    return 0


def builtin_scene_text(name):
    """The file of built-in scene ``name`` as shipped (package data, so a wheel user gets it
    too; its comments kept); ValueError naming ``--show`` and the built-in scenes."""
    import difflib  # here, not above: `samplab --help` need not load it

    names = raytrace.builtin_scenes()
    if name not in names:
        close = difflib.get_close_matches(name, names, n=1, cutoff=0.6)
        hint = f"did you mean {close[0]}? " if close else ""
        raise ValueError(f"--show {name!r}: not a built-in scene; {hint}built-in: {', '.join(names)}")
    return (raytrace.scene.SCENE_DIR / f"{name}.toml").read_text(encoding="utf-8")


MIN_PNG_WIDTH = 384      # a render narrower than this is a thumbnail on a slide


def write_image(path, image, scale=None):
    """PNG (values clipped to [0, 1], 8 bits, through scikit-image; each pixel ``scale`` x
    ``scale`` PNG pixels, nearest neighbour) or .npy, atomically."""
    import numpy as np  # here, not above: `samplab --help` loads no numpy

    with atomic_path(path) as tmp:
        if path.lower().endswith(".npy"):
            np.save(tmp, image)
        else:
            from skimage import io  # on use: skimage.io costs 0.24 s
            if scale is None:
                scale = max(1, -(-MIN_PNG_WIDTH // image.shape[1]))
            # one float copy, scaled and rounded in place: a 20000 x 20000 render's PNG
            # must not need three times the image in memory
            scaled = np.clip(image, 0, 1)
            scaled *= 255
            np.round(scaled, out=scaled)
            pixels = scaled.astype(np.uint8)
            if scale > 1:
                pixels = np.repeat(np.repeat(pixels, scale, axis=0), scale, axis=1)
            io.imsave(tmp, pixels, check_contrast=False)


def run_render(args):
    check_suffix(args.output, (".png", ".npy"), "-o")
    if args.scale is not None:
        samplers.check_int(args.scale, "--scale")
    (sampler,) = chosen_samplers(args, one=True)
    strategy = strategies(args, one=True)
    scene = chosen_scene(args, RENDER_BYTES * (args.scale or 1) ** 2)
    image = raytrace.render(scene, sampler, args.spp, strategy=strategy, rng=args.seed,
                            engine=args.engine, workers=args.workers)
    write_image(args.output, image, args.scale)
    tell_written()
    return 0


def run_reference(args):
    import numpy as np  # here, not above: `samplab --help` loads no numpy

    check_suffix(args.output, (".npy",), "-o")
    if args.bound:
        check_suffix(args.bound, (".npy",), "--bound")
    scene = chosen_scene(args, REFERENCE_BYTES)
    start = time.perf_counter()
    ref = raytrace.reference(scene, progress=args.progress)
    seconds = time.perf_counter() - start
    with atomic_path(args.output) as tmp:
        np.save(tmp, ref.image)
    if args.bound:
        with atomic_path(args.bound, "--bound") as tmp:
            np.save(tmp, ref.bound)
    print(dumps({"exact": ref.exact, "bound": ref.max_bound, "bound_kind": ref.bound_kind,
                      "confidence": ref.confidence, "method": ref.method,
                      "seconds": round(seconds, 4)}))
    return 0
