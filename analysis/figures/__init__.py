"""The pictures: samplab's matplotlib style and atomic PNG writing (`style`), the
charts of one result each (`plots`: periodogram, convergence, pareto, variance), the
figure that shows a sampler's guaranteed strata (`strata`), and the lecture figures with
their index (`lecture`, `make_figures`). Each module loads on first use.
"""

import lazy_loader as _lazy

__getattr__, __dir__, _ = _lazy.attach(
    __name__, submodules=["lecture", "make", "plots", "strata", "style"],
    submod_attrs={"lecture": ["FIGURES"], "make": ["COMMANDS", "make_figures"]})

__all__ = ["COMMANDS", "FIGURES", "make_figures"]
