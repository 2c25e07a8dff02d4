"""Error analysis of sampling patterns: integrands, spectra, discrepancy, convergence, CLI.

Every submodule loads on first use (scikit-image's `lazy_loader`: ``analysis.table``
imports `analysis.table` when it is first named), so ``samplab --help`` and
``import analysis`` load no numpy; ``EAGER_IMPORT=1`` loads everything at once.
"""

import lazy_loader as _lazy

__version__ = "0.1.0"

_SUBMODULES = ["audit", "best_known", "cli", "convergence", "defaults", "demo", "discrepancy",
               "error_spectrum", "explain", "explore", "figures", "formats", "fourier",
               "integrands", "intervals", "listings", "metrics", "pointset", "report", "results",
               "spatial", "spectrum", "studies", "table", "timing", "variance"]

__getattr__, __dir__, _ = _lazy.attach(
    __name__, submodules=_SUBMODULES,
    submod_attrs={"integrands": ["INTEGRANDS", "Integrand", "get_integrand"]})

__all__ = ["INTEGRANDS", "Integrand", "get_integrand", "__version__"]
