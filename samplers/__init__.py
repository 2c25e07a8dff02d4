"""Point sets in [0, 1)^d for pixel integration, and the maps that go with them.

Every sampler is ``f(n, dim=2, *, rng=None, batch=None) -> ndarray`` of shape
``(n, dim)`` or ``(batch, n, dim)``, float64 in [0, 1); `get` and `names` use the
command-line names, and `resolve` the one `SamplerInfo` (function, facts, claims,
forms) that consumers work from, given a name, a callable or one. A registered sampler may carry a `CompiledForm` (its draws and
the compiled routine that builds points from them; `samplers.kernels` holds the
built-in ones), which compiled consumers use instead of its name. `check_int`,
`check_batch` and `as_generator` are the validation every sampler applies, public for
the other packages' boundaries; `check_points` the check of what a sampler returns,
which calling a `SamplerInfo` applies to every sampler, a plugin's included.
`philox4x32` (Philox4x32-10) is the counter-based generator a renderer draws its
samples from as pure functions of their index.
"""

from .families.cmj import cmj
from ._disk import DISK_MAPS, concentric_map, disk_map, naive_map, polar_map
from ._factor import balanced_factors
from ._groups import PAIRINGS, padding_draws, random_orders, stratified_groups
from ._integers import fair_integers, modulo_counts
from .families.nqueens import nqueens
from .families.lattice import (fibonacci_index, generating_vector, kronecker, kronecker_alpha,
                               kronecker_table, lattice, lattice_table)
from .families.oa import bose_array, oa, oa_jittered
from .families.owen import nested_uniform_scramble, sobol_owen
from .families.pmj import pmj02
from .families.poisson import poisson
from .families.qmc import halton, sobol
from ._registry import SamplerInfo, get, info, names, register, resolve, unregister
from . import _builtin  # noqa: F401  (registers the built-in samplers)
from ._check_form import check_form, check_pattern
from ._source import CompiledForm, check_points
from .families.stratified import grid4d, jittered, multijitter, nrooks, uniform
from ._pattern import NO_TABLES, StreamPattern
from ._streams import (bounded, fisher_yates, key_words, philox4x32, stream_uniforms, stream_words,
                       word_uniforms)
from .families.bluenoise import dithered, void_and_cluster
from .families.zsobol import zsobol, zsobol_joint, zsobol_plain
from ._validate import ONE_MINUS, as_generator, available_memory, check_batch, check_int, check_memory

__all__ = [
    "NO_TABLES", "StreamPattern", "check_pattern", "fisher_yates", "stream_uniforms", "stream_words", "CompiledForm", "DISK_MAPS", "dithered", "void_and_cluster", "ONE_MINUS", "PAIRINGS", "SamplerInfo", "as_generator",
    "available_memory", "balanced_factors", "bounded", "check_batch", "check_form", "check_int", "check_points", "check_memory", "cmj", "concentric_map", "disk_map",
    "fair_integers", "get", "grid4d", "halton", "info", "jittered", "key_words", "modulo_counts",
    "multijitter", "naive_map", "fibonacci_index", "generating_vector", "kronecker",
    "kronecker_alpha", "kronecker_table", "lattice", "lattice_table", "names", "nqueens",
    "nested_uniform_scramble", "nrooks", "oa", "oa_jittered", "padding_draws", "bose_array", "philox4x32", "pmj02", "poisson", "polar_map", "random_orders",
    "register", "resolve", "sobol", "sobol_owen", "stratified_groups", "uniform", "unregister", "word_uniforms", "zsobol", "zsobol_joint", "zsobol_plain",
]
