"""Sampler registry: names to sampler objects, each with its function, facts, claims
and compiled form (`samplers._builtin` registers the built-in ones)."""

from __future__ import annotations

import operator
import os
import traceback
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable

from ._source import CompiledForm, check_points


DEFAULT_CLAIMS = ("replicates_independent", "in_unit_cube", "unbiased", "projections_even")


@dataclass(frozen=True)
class SamplerInfo:
    """A sampler: its function and every fact the consumers need, resolved once.

    `resolve` returns one for a registered name, ``module:function``,
    ``path/to/file.py:function``, an entry point's name or a bare callable, and every
    public entry (render, table, audit, spectra, ...) calls it once; calling the object
    calls its function, so it stands wherever a sampler function does.

    ``dims`` is the tuple of allowed dimensions (``None``: any); ``unbiased`` says
    whether every point is uniformly distributed, so pixel estimates are unbiased;
    ``compiled`` is the sampler's `CompiledForm` (its draws and the routine that
    builds points from them), or None where only the numpy function exists;
    ``sizes`` says which point counts it takes (a predicate of n; None: every n >= 1),
    read through `accepts`; ``claims`` what `samplab audit` checks beyond every
    sampler's defaults (independent replicates, points in [0, 1), even projections,
    and ``unbiased``): 'latin' (True, or 'power-of-two' for nets), 't_value' of
    dimensions 0 and 1 at powers of two, 'progressive', 'randomization', 'rmse_class'
    ('white', 'stratified' or 'net': RMSE slopes on an edge and a smooth integrand),
    'grid' ('balanced': one point per cell of `balanced_factors`; 'pairs': of an s x s
    grid in every pair of dimensions). A ``screen`` sampler correlates pixels on
    purpose: the renderer calls it with ``pixels=`` (column, row) per pattern,
    ``resolution=`` and one seed for the whole image. A ``serial`` sampler makes its
    patterns one at a time (poisson's dart throwing): tables leave it out unless it is
    named, and figures draw fewer of its patterns. ``registered`` is False for a bare
    callable that `resolve` wrapped.
    """

    name: str
    function: Callable
    summary: str = ""
    reference: str = ""
    default_dim: int = 2
    dims: tuple[int, ...] | None = None
    unbiased: bool = True
    compiled: CompiledForm | None = None
    sizes: Callable[[int], bool] | None = None
    claims: dict = field(default_factory=dict)
    screen: bool = False
    serial: bool = False
    registered: bool = True

    def __call__(self, *args, **keywords):
        """``function(*args, **keywords)``: the sampler's points, checked (see above)."""
        try:
            points = self.function(*args, **keywords)
        except ValueError as exc:
            if self._own or _raised_in_samplers(exc):
                raise                   # a count or an argument refused in samplab's words
            # a plugin's ValueError may refuse a count or be its bug (a numpy reshape): in
            # both cases the user needs its name and line, and it stays a ValueError
            raise ValueError(f"sampler {self.where} raised ValueError{_location(exc, self._file)}: "
                             f"{_one_line(exc)}") from exc
        except TypeError as exc:
            if not self._own and len(traceback.extract_tb(exc.__traceback__)) == 1:
                # raised by the call itself: the function does not take the signature
                raise TypeError(f"sampler {self.where} does not take the sampler call "
                                f"f(n, dim=2, *, rng=None, batch=None): {_one_line(exc)}") from None
            if _raised_in_samplers(exc):
                raise                   # check_int and the like, refusing an argument
            raise self._fault(exc) from exc
        except MemoryError:
            raise
        except Exception as exc:
            raise self._fault(exc) from exc
        return check_points(points, _shape(args, keywords), f"sampler {self.where} returned")

    @property
    def _own(self) -> bool:
        """Whether the function is samplab's (its errors are already in its words)."""
        return (getattr(self.function, "__module__", None) or "").split(".")[0] == "samplers"

    @property
    def _file(self):
        return getattr(getattr(self.function, "__code__", None), "co_filename", None)

    @property
    def where(self) -> str:
        """The sampler's name, quoted, with where its function comes from when the
        name does not say it: for messages."""
        module = getattr(self.function, "__module__", None) or ""
        if ":" in self.name or module.split(".")[0] == "samplers":
            return repr(self.name)
        origin = self.reference if ":" in self.reference else (
            f"{module}:{getattr(self.function, '__qualname__', '?')}")
        return f"{self.name!r} ({origin})"

    def _fault(self, exc):
        """ValueError naming the sampler, the exception and the line that raised it."""
        return ValueError(f"sampler {self.where} failed{_location(exc, self._file)}: "
                          f"{type(exc).__name__}: {_one_line(exc)}")

    def __reduce__(self):
        # a registered sampler travels to worker processes by name (its size predicate
        # may be a lambda, which pickle refuses)
        if self.registered and _REGISTRY.get(self.name) is self:
            return info, (self.name,)
        return super().__reduce__()

    def accepts(self, n: int) -> bool:
        """Whether the sampler takes ``n`` points (an int >= 1)."""
        return n >= 1 and (self.sizes is None or bool(self.sizes(n)))

    def takes_dim(self, dim: int) -> bool:
        """Whether the sampler draws ``dim``-dimensional points (`dims`)."""
        return self.dims is None or dim in self.dims

    @property
    def permuted(self) -> bool:
        """Whether padding reorders this sampler's group by a random permutation: not
        for independent uniform points (`CompiledForm.permuted`), whose permutation
        changes nothing in distribution and whose draws are skipped."""
        return self.compiled is None or self.compiled.permuted

    def check_spp(self, n, what="spp"):
        """ValueError unless the sampler takes ``n`` points, in its own words."""
        if self.accepts(n):
            return
        try:
            self.function(n, self.default_dim, rng=0)
            reason = ""
        except ValueError as exc:
            reason = f": {exc}"
        raise ValueError(f"{what}={n} is not a sample count sampler {self.name!r} takes{reason}")


def _shape(args, keywords):
    """The shape a call ``(n, dim, batch=)`` must return: (n, dim) or (batch, n, dim),
    None where the call leaves a size to the function (an unstated dim)."""
    def size(value):
        try:
            return operator.index(value)
        except TypeError:
            return None
    n = size(args[0] if args else keywords.get("n"))
    dim = size(args[1] if len(args) > 1 else keywords.get("dim"))
    batch = keywords.get("batch")
    return (n, dim) if batch is None else (size(batch), n, dim)


def _raised_in_samplers(exc):
    frames = traceback.extract_tb(exc.__traceback__)
    # samplers/ and its families/ and kernels/ folders
    folder = os.path.dirname(os.path.abspath(frames[-1].filename)) if frames else ""
    return folder == _HERE or folder.startswith(_HERE + os.sep)


def _location(exc, own=None):
    """' at file, line k' of the innermost frame in the file ``own`` (the plugin's, where
    its fault most likely lies) or else the innermost frame (a SyntaxError's own place),
    or '' without a traceback."""
    if isinstance(exc, SyntaxError) and exc.filename:
        return f" at {exc.filename}, line {exc.lineno}"
    frames = traceback.extract_tb(exc.__traceback__)
    mine = [frame for frame in frames if own is not None and frame.filename == own]
    frame = (mine or frames or [None])[-1]
    return f" at {frame.filename}, line {frame.lineno}" if frame is not None else ""


def _one_line(exc):
    if isinstance(exc, SyntaxError):
        return exc.msg
    return " ".join(str(exc).split()) or "(no message)"


_HERE = os.path.dirname(os.path.abspath(__file__))
_REGISTRY: dict[str, SamplerInfo] = {}


def _facts(name, function, summary, reference, default_dim, dims, unbiased, compiled, sizes,
           claims, screen, serial, registered=True):
    if not isinstance(name, str) or not name or any(c.isspace() or c == "," for c in name):
        raise ValueError(f"name must be a non-empty string without spaces or commas, got {name!r}")
    if not callable(function):
        raise TypeError(f"function must be callable, got {function!r}")
    if sizes is not None and not callable(sizes):
        raise TypeError(f"sizes must be a predicate of n or None, got {sizes!r}")
    if compiled is not None and not isinstance(compiled, CompiledForm):
        raise TypeError(f"compiled must be a samplers.CompiledForm or None, got {compiled!r}")
    if claims is not None and not isinstance(claims, dict):
        raise TypeError(f"claims must be a dict or None, got {claims!r}")
    defaults = dict.fromkeys(DEFAULT_CLAIMS, True)
    defaults["unbiased"] = bool(unbiased)
    return SamplerInfo(name, function, summary, reference, default_dim,
                       None if dims is None else tuple(dims), bool(unbiased), compiled, sizes,
                       {**defaults, **(claims or {})}, bool(screen), bool(serial), registered)


def register(name, function, *, summary="", reference="", default_dim=2, dims=None,
             unbiased=True, compiled=None, sizes=None, claims=None, screen=False, serial=False,
             replace=False):
    """Register ``function(n, dim=2, *, rng=None, batch=None)`` under ``name``, with
    every fact of it (see `SamplerInfo`); returns its `SamplerInfo`.

    ``compiled``, a `CompiledForm`, lets compiled consumers (the renderer's numba
    engine) build the sampler's points from its own draws without knowing its name.

    Examples
    --------
    >>> import numpy as np
    >>> def centred(n, dim=2, *, rng=None, batch=None):
    ...     shape = (n, dim) if batch is None else (batch, n, dim)
    ...     return np.full(shape, 0.5)
    >>> register("centred", centred, summary="every point at the centre", unbiased=False).name
    'centred'
    >>> get("centred")(2).tolist()
    [[0.5, 0.5], [0.5, 0.5]]
    >>> unregister("centred")
    """
    entry = _facts(name, function, summary, reference, default_dim, dims, unbiased, compiled,
                   sizes, claims, screen, serial)
    if name in _REGISTRY and not replace:
        raise ValueError(f"a sampler named {name!r} is already registered; pass replace=True")
    _REGISTRY[name] = entry
    return entry


def resolve(sampler) -> SamplerInfo:
    """The `SamplerInfo` of ``sampler``: itself, a name `info` knows, or a callable.

    A callable that is a registered sampler's function resolves to that sampler (so
    ``samplers.jittered`` carries jittered's facts); any other callable with the
    sampler signature to an unregistered `SamplerInfo` with the default facts (unbiased,
    any dimension, every n, no compiled form) and no claims beyond the defaults.

    Examples
    --------
    >>> import samplers
    >>> resolve(samplers.jittered).name, resolve("nrooks").claims["latin"]
    ('jittered', True)
    """
    if isinstance(sampler, SamplerInfo):
        return sampler
    if isinstance(sampler, str):
        return info(sampler)
    if callable(sampler):
        for entry in _REGISTRY.values():
            if entry.function is sampler:
                return entry
        name = getattr(sampler, "__name__", None) or type(sampler).__name__
        summary = ((getattr(sampler, "__doc__", None) or "").strip().splitlines() or [""])[0]
        return _facts(name if name.isidentifier() else "sampler", sampler, summary, "", 2, None,
                      True, None, None, None, False, False, registered=False)
    raise TypeError(f"sampler must be a name from samplers.names(), 'module:function', "
                    f"'path/to/file.py:function' or a callable, got {sampler!r}")


def unregister(name):
    """Remove a sampler registered with `register`."""
    info(name)
    del _REGISTRY[name]


def info(name) -> SamplerInfo:
    """The `SamplerInfo` of ``name``; ValueError listing the valid names otherwise.

    Besides the registered names, ``name`` may be ``module:function`` or
    ``path/to/file.py:function`` (any function with the sampler signature), or a name
    an installed package registers through the entry-point group ``samplab.samplers``;
    such a sampler is registered under that name on first use, with no claims beyond
    the defaults, so every consumer of names (render, table, audit, ...) takes it.
    """
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        pass
    if isinstance(name, str) and (":" in name or name in _entry_points()):
        function = load_function(name)
        summary = ((function.__doc__ or "").strip().splitlines() or [""])[0]
        point = _entry_points().get(name)
        # a function may carry its form (a `CompiledForm`, a pattern's included)
        register(name, function, summary=summary or f"loaded from {name}",
                 reference=name if point is None else point.value,
                 compiled=getattr(function, "compiled", None))
        return _REGISTRY[name]
    import difflib

    close = difflib.get_close_matches(name, names(), n=1) if isinstance(name, str) else []
    hint = f"did you mean {close[0]}? " if close else ""
    raise ValueError(f"unknown sampler {name!r}; {hint}valid names: {', '.join(names())} "
                     "(or module:function, path/to/file.py:function)") from None


ENTRY_POINT_GROUP = "samplab.samplers"


@lru_cache(maxsize=1)
def _entry_points() -> dict:
    """{name: entry point} of the installed packages' samplers, read once a process
    (scanning the installed distributions costs milliseconds, and names() is asked often)."""
    from importlib.metadata import entry_points

    return {point.name: point for point in entry_points(group=ENTRY_POINT_GROUP)}


def load_function(text):
    """The function that ``module:function``, ``path/to/file.py:function`` or an entry
    point's name stands for; ValueError saying what is missing."""
    import importlib
    import importlib.util

    points = _entry_points()
    if text in points:
        try:
            function = points[text].load()
        except Exception as exc:              # a plugin's own import error, named
            raise ValueError(f"sampler {text!r}: its entry point {points[text].value!r} does "
                             f"not load{_location(exc)} ({type(exc).__name__}: "
                             f"{_one_line(exc)})") from None
    else:
        where, _, attr = text.rpartition(":")
        if where.endswith(".py"):
            if not os.path.isfile(where):
                raise ValueError(f"sampler {text!r}: no such file {where!r}")
            spec = importlib.util.spec_from_file_location(
                os.path.splitext(os.path.basename(where))[0], where)
            module = importlib.util.module_from_spec(spec)
            try:
                spec.loader.exec_module(module)
            except Exception as exc:          # the plugin's own syntax or import-time error
                raise ValueError(f"sampler {text!r}: {where} does not load"
                                 f"{_location(exc, spec.origin)} "
                                 f"({type(exc).__name__}: {_one_line(exc)})") from None
        else:
            try:
                module = importlib.import_module(where)
            except ImportError as exc:
                raise ValueError(f"sampler {text!r}: cannot import module {where!r} ({exc})") from None
            except Exception as exc:
                raise ValueError(f"sampler {text!r}: module {where!r} does not load"
                                 f"{_location(exc)} ({type(exc).__name__}: "
                                 f"{_one_line(exc)})") from None
        function = getattr(module, attr, None)
    if not callable(function):
        raise ValueError(f"sampler {text!r}: no function {text.rpartition(':')[2]!r} there")
    return function


def get(name):
    """The sampler function registered as ``name`` (see `names`)."""
    return info(name).function


def names() -> list[str]:
    """Names of the registered samplers, in registration order, then those of
    installed packages (entry-point group ``samplab.samplers``) not yet loaded."""
    return list(_REGISTRY) + [name for name in _entry_points() if name not in _REGISTRY]
