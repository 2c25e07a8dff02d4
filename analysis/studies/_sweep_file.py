"""A sweep file: its keys, checked, and the cases it describes (docs/sweeps.md)."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from raytrace import DEFAULT_STRATEGY, check_strategy, load_scene
from samplers import check_int

from ..cases import Case, parse_sampler
from ..integrands import get_integrand

SWEEP_KEYS = {"name", "seed", "trials", "output", "scenes", "integrands", "samplers",
              "strategies", "spp"}

@dataclass(frozen=True)
class SweepCase:
    """Case ``index`` of a sweep: ``case`` (`analysis.cases.Case`, its count the spp of a
    scene or the points of an integrand's estimate) on ``target``, a scene (``kind``
    'scene', named as the sweep file names it) or an integrand ('integrand')."""
    index: int
    kind: str
    target: str
    case: Case


@dataclass(frozen=True)
class Sweep:
    name: str
    seed: int
    trials: int
    output: Path
    cases: tuple


def _list(data, key, kind=str):
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, kind) and not isinstance(v, bool)
                                               for v in value):
        raise ValueError(f"{key} must be a list of {kind.__name__}s, got {value!r}")
    return value


def load_sweep(path) -> Sweep:
    """Read and validate a sweep file (see docs/sweeps.md); ValueError names the key."""
    path = Path(path)
    data = _sweep_data(path)
    seed = check_int(data.get("seed", 0), "seed", minimum=0)
    trials = check_int(data.get("trials", 8), "trials", minimum=2)
    scenes, integrands, names = _targets_and_samplers(path, data)
    strategies = [check_strategy(v, "strategies[i]") for v in _list(data, "strategies")] or \
        [DEFAULT_STRATEGY]
    spps = [check_int(v, "spp[i]") for v in _list(data, "spp", int)] or [16]
    targets = [("scene", s) for s in scenes] + [("integrand", i) for i in integrands]
    cases = []
    for kind, target in targets:
        # each sampler spec read as everywhere (`analysis.cases.parse_sampler`): NAME+joint
        # on a scene keeps its strategy whatever the list, NAME+pad pairs an integrand's 2D
        # groups; a case that two specs name is run once
        parsed = dict.fromkeys(parse_sampler(spec, strategy, target=kind) for spec in names
                               for strategy in (strategies if kind == "scene" else [None]))
        for name, strategy in parsed:
            for spp in spps:
                cases.append(SweepCase(len(cases), kind, target, Case(name, spp, strategy)))
    return Sweep(str(data.get("name", path.stem)), seed, trials, _output(path, data), tuple(cases))


def _sweep_data(path):
    """The sweep file's TOML table, its keys checked."""
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"sweep file {str(path)!r} does not exist") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: not valid TOML: {exc}") from None
    unknown = sorted(set(data) - SWEEP_KEYS)
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown key; valid keys: {', '.join(sorted(SWEEP_KEYS))}")
    return data


def _targets_and_samplers(path, data):
    """(scenes, integrands, samplers) of the sweep, each loaded or resolved once."""
    scenes, integrands = _list(data, "scenes"), _list(data, "integrands")
    if not scenes and not integrands:
        raise ValueError("scenes or integrands must name at least one target")
    for scene in scenes:
        load_scene(scene if not scene.endswith(".toml") else path.parent / scene)
    for name in integrands:
        get_integrand(name)
    names = _list(data, "samplers")
    if not names:
        raise ValueError("samplers must name at least one sampler")
    return scenes, integrands, names


def _output(path, data):
    """The results file beside the sweep file (.parquet where pyarrow is, else .csv)."""
    output = data.get("output", f"{data.get('name', path.stem)}")
    if not isinstance(output, str):
        raise ValueError(f"output must be a file name, got {output!r}")
    output = path.parent / output
    if not output.suffix:
        output = output.with_suffix(".parquet" if _has_pyarrow() else ".csv")
    return output


def _has_pyarrow():
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        return False
    return True
