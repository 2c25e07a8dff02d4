"""Point sets in [0, 1)^d for pixel integration, and the maps that go with them.

Every sampler is ``f(n, dim=2, *, rng=None, batch=None) -> ndarray`` of shape
``(n, dim)`` or ``(batch, n, dim)``, float64 in [0, 1); `get` and `names` use the
command-line names, and `resolve` the one `SamplerInfo` (function, facts, claims,
forms) that consumers work from, given a name, a callable or one. The built-in
samplers live in `samplers.families` (a module a family, its compiled half beside it)
and are registered, and made public here, by `samplers._builtin`. A registered sampler
may carry a `CompiledForm` (its draws, the routine that builds points from them, and
its per-pixel `StreamPattern`), which compiled consumers use instead of its name. `check_int`,
`check_batch` and `as_generator` are the validation every sampler applies, public for
the other packages' boundaries; `check_points` the check of what a sampler returns,
which calling a `SamplerInfo` applies to every sampler, a plugin's included.
`philox4x32` (Philox4x32-10) is the counter-based generator a renderer draws its
samples from as pure functions of their index.
"""

from ._disk import DISK_MAPS, concentric_map, disk_map, naive_map, polar_map
from ._factor import balanced_factors
from ._groups import GROUP_FALLBACK, PAIRINGS, group_samplers, padding_draws, random_orders, stratified_groups
from ._integers import fair_integers, modulo_counts
from .families.lattice import (fibonacci_index, generating_vector, kronecker_alpha, kronecker_table,
                               lattice_table)
from .families.nqueens import nqueens_base
from .families.oa import bose_array
from .families.owen import nested_uniform_scramble
from ._registry import SamplerInfo, get, info, names, register, resolve, unregister
from ._builtin import *  # noqa: F403  (registers the built-in samplers; their functions)
from ._builtin import REFERENCE_SAMPLER, __all__ as _samplers
from ._check_form import check_form, check_pattern
from ._source import CompiledForm, check_points
from ._pattern import NO_TABLES, StreamPattern
from ._streams import (bounded, fisher_yates, key_words, philox4x32, stream_uniforms, stream_words,
                       word_uniforms)
from .families.bluenoise import void_and_cluster
from ._validate import ONE_MINUS, as_generator, available_memory, check_batch, check_int, check_memory

__all__ = sorted([
    "CompiledForm", "DISK_MAPS", "GROUP_FALLBACK", "NO_TABLES", "ONE_MINUS", "PAIRINGS", "SamplerInfo", "StreamPattern",
    "as_generator", "available_memory", "balanced_factors", "bose_array", "bounded", "check_batch",
    "check_form", "check_int", "check_memory", "check_pattern", "check_points", "concentric_map",
    "disk_map", "fair_integers", "fibonacci_index", "fisher_yates", "generating_vector", "get",
    "info", "key_words", "kronecker_alpha", "kronecker_table", "lattice_table", "modulo_counts",
    "naive_map", "names", "nested_uniform_scramble", "nqueens_base", "padding_draws", "philox4x32", "polar_map",
    "REFERENCE_SAMPLER", "group_samplers", "random_orders", "register", "resolve", "stratified_groups", "stream_uniforms", "stream_words",
    "unregister", "void_and_cluster", "word_uniforms", *_samplers,
])
