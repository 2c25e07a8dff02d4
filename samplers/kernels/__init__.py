"""samplers' compiled routines (numba): points rebuilt from a sampler's own draws.

Importing this module imports numba (about 0.3 s), so nothing else in `samplers`
imports it at load time; the compiled forms of the registry (`CompiledForm`) load it
when they build points, and `raytrace`'s kernels call its per-coordinate routines
inside their loops. Each routine repeats, number for number, what the numpy sampler
computes from the same draws:

- `stratum_coordinate`: one coordinate of `uniform` or `jittered` from its uniform;
- `owen_coordinate`: one coordinate of `sobol_owen` from its Sobol digits and seed;
- `pmj02_points`: whole `pmj02` patterns from its 53-bit draws;
- `coded_permutations`: permutations of up to 20 elements from their codes;
- `philox4x32_words`: the counter-based generator of `samplers._streams` (Philox4x32-10);
- `pattern`: a sampler's compiled per-pixel pattern (`samplers.StreamPattern`), and
  `pixel_words`, `word_uniform`, `bounded_word`, `shuffle_words`, `fisher_yates_words`,
  the render's words as the patterns use them;
- `cache_root`: the per-user folder of the kernels' disk caches (``$SAMPLAB_CACHE_DIR``
  moves it), never inside the installed package;
- `drop_stale_caches`: cached kernels dropped when a source they compile in changes.
"""

from __future__ import annotations

import os

from ._base import (ONE_MINUS, available, coded_permutations, jit, multijitter_points, numba,
                    oa_points, owen_coordinate, philox4x32_words, pmj02_points, stratum_coordinate)
from ._cache import cache_root, drop_stale_caches, install_locator

# a file of the families' folder, for its caches' stamp
_FAMILIES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "families",
                         "__init__.py")
from ._pattern import (PATTERN_TYPE, SIGNATURE as PATTERN_SIGNATURE, pattern, pattern_addresses,
                       pattern_at)
from ._words import (bounded_word, fisher_yates_words, pixel_words, shuffle_words,
                     word_uniform)

# numba keys a kernel's cache by its own file; these compile in each other's (`_cache`),
# and the families' compiled halves compile in these
drop_stale_caches(__file__, (), "samplers-kernels")
drop_stale_caches(_FAMILIES, ("*.py",), "samplers-families")

__all__ = ["PATTERN_SIGNATURE", "PATTERN_TYPE", "bounded_word", "fisher_yates_words", "pattern", "pattern_addresses", "pattern_at",
           "pixel_words", "shuffle_words", "word_uniform", "ONE_MINUS", "available", "cache_root", "coded_permutations",
           "drop_stale_caches", "install_locator", "jit",
           "multijitter_points", "numba", "oa_points", "owen_coordinate", "philox4x32_words", "pmj02_points", "stratum_coordinate"]
