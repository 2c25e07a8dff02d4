"""Studies built from many measurements: sweeps over scenes, samplers and counts on a
process pool or Dask (`sweep`), the coverage of the error bars (`coverage`), and the
stability report that measures every known failure mode (`stability`). Each module loads
on first use.
"""

import lazy_loader as _lazy

__getattr__, __dir__, _ = _lazy.attach(
    __name__, submodules=["coverage", "stability", "sweep"],
    submod_attrs={"stability": ["CHECKS", "stability_report"],
                  "sweep": ["load_sweep", "read_table", "run_sweep", "summary"]})

__all__ = ["CHECKS", "load_sweep", "read_table", "run_sweep", "stability_report", "summary"]
