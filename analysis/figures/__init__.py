"""The pictures: samplab's matplotlib style and atomic PNG writing (`style`), the
charts of one result each (`plots`: periodogram, convergence, pareto, variance), and
the lecture figures with their index (`lecture`, `make_figures`).
"""

from .lecture import FIGURES
from .make import COMMANDS, make_figures

__all__ = ["COMMANDS", "FIGURES", "make_figures"]
