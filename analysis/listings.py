"""What samplab has, as tables: the samplers, the built-in scenes and the integrands
(``samplab samplers``, ``scenes``, ``integrands``), one line each as text."""

from __future__ import annotations

import raytrace
import samplers

from .integrands import INTEGRANDS
from .results import Column, Report, table


def sampler_listing():
    """Every registered sampler: name, dimensions, summary and reference."""
    rows = []
    for name in samplers.names():
        info = samplers.info(name)
        rows.append({"name": name, "summary": info.summary, "reference": info.reference,
                     "default_dim": info.default_dim})
    shown = [{**r, "line": f"{r['summary']} [{r['reference']}]"} for r in rows]
    columns = [Column("name"), Column("line", "description", csv=False), Column("summary", shown=False),
               Column("reference", shown=False), Column("default_dim", shown=False)]
    return Report((table(columns, shown, header=False),), data=rows)


def scene_listing():
    """Every built-in scene: name, world, resolution and lens."""
    rows = []
    for name in raytrace.builtin_scenes():
        scene = raytrace.load_scene(name)
        cam = scene.camera
        lens = "pinhole" if cam.aperture_radius_mm == 0 else f"{cam.aperture} R={cam.aperture_radius_mm:g} mm"
        rows.append({"name": name, "world": scene.world.kind,
                     "resolution": f"{cam.resolution[0]}x{cam.resolution[1]}", "lens": lens})
    columns = [Column("name"), Column("world"), Column("resolution"), Column("lens")]
    return Report((table(columns, rows, header=False),), data=rows)


def integrand_listing():
    """Every integrand: name, dimensions, description and exact integral (None: drawn per trial)."""
    rows = [{"name": name, "dim": f.dim, "description": f.description, "exact": f.exact}
            for name, f in INTEGRANDS.items()]
    shown = [{**r, "dims": f"{r['dim']}D", "line": f"{r['description']} ({_exact(r['exact'])})"}
             for r in rows]
    columns = [Column("name"), Column("dims", csv=False), Column("dim", shown=False),
               Column("line", "description", csv=False), Column("description", shown=False),
               Column("exact", shown=False)]
    return Report((table(columns, shown, header=False),), data=rows)


def _exact(value):
    return "exact per trial" if value is None else f"exact {value:.6f}"
