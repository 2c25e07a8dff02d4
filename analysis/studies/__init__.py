"""Studies built from many measurements: sweeps over scenes, samplers and counts on a
process pool or Dask (`sweep`), and the stability report that measures every known
failure mode (`stability`).
"""

from .stability import CHECKS, stability_report
from .sweep import load_sweep, read_table, run_sweep, summary

__all__ = ["CHECKS", "load_sweep", "read_table", "run_sweep", "stability_report", "summary"]
