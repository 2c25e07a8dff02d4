"""The defaults and names that the library and the command line share, without numpy
(the command line builds its parsers from them before it loads anything else)."""

#: the scene of a table, the tour and the explorer when none is named
DEFAULT_SCENE = "checker-tilted"

#: what a command's table prints as (`analysis.results.render`)
FORMATS = ("text", "markdown", "json", "csv")

#: what a figure is written as, from the suffix of its path (matplotlib's own writers)
FIGURE_FORMATS = ("png", "svg", "pdf")

#: the rows of an error table beyond the render strategies: the adaptive samplers' budget rows
TABLE_STRATEGIES_EXTRA = ("adaptive",)

#: bytes a point coordinate costs while it is made and written, about 1.5 x the peak RSS
#: measured for 4,194,304 2D points (sobol-owen, multijitter): 31 B as .npy, 135 B as csv
POINT_BYTES = {"binary": 48, "text": 200}

#: the coverage study's defaults (`analysis.studies.coverage.coverage_study`)
COVERAGE_PER_INTERVAL = (2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64)
COVERAGE_SAMPLERS = ("uniform", "jittered", "sobol", "sobol-owen", "lattice")
COVERAGE_INTERVALS = 400
