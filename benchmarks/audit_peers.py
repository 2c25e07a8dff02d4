"""`samplab audit` on code nobody here wrote: Mitsuba 3's samplers and QMCPy's digital nets.

Each sampler gives 32 replicates (seeds 0..31) of one pixel's samples, 4 dimensions:
Mitsuba's through its Python sampler API (scalar variant: `seed(s)`, then per sample two
`next_2d()` calls, the pixel pair and the lens pair, and `advance()`), QMCPy's `DigitalNetB2` with its `LMS_DS`
(linear matrix scramble and digital shift) and `NUS` (nested uniform scrambling)
randomizations. The claims checked are what each one's documentation says it is.
Run in the peers environment (`make bench-peers` builds it; `pip install qmcpy`):
    python benchmarks/audit_peers.py [-o build/audit-peers.md]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import _path  # noqa: F401  (must precede the samplers import)
import numpy as np  # noqa: E402

REPLICATES, N, N_ORTHOGONAL = 32, 64, 49
NET = {"latin": "power-of-two", "t_value": 0, "progressive": True}
# what each peer's documentation claims, in the audit's terms
MITSUBA = {"independent": {}, "stratified": {}, "multijitter": {"latin": True},
           "orthogonal": {"latin": True}, "ldsampler": {"latin": "power-of-two", "t_value": 0}}
QMCPY = {"LMS_DS": {**NET, "randomization": "affine"}, "NUS": {**NET, "randomization": "owen"}}
DEFAULTS = {"replicates_independent": True, "in_unit_cube": True, "unbiased": True,
            "projections_even": True}


def mitsuba_replicates(name, n):
    """n samples of one pixel per replicate, as Mitsuba's scalar integrators ask for
    them: per sample the pixel pair, the lens pair, then ``advance()``. (Its vectorised
    variants spread a wavefront over pixels and samples in an order of their own, so a
    lane is not a sample index.)"""
    import mitsuba as mi

    mi.set_variant("scalar_rgb")
    sampler = mi.load_dict({"type": name, "sample_count": n})
    out = []
    for seed in range(REPLICATES):
        sampler.seed(seed)
        points = []
        for _ in range(n):
            pixel, lens = sampler.next_2d(), sampler.next_2d()
            points.append([pixel[0], pixel[1], lens[0], lens[1]])
            sampler.advance()
        out.append(np.array(points, dtype=np.float64))
    return np.stack(out)


def qmcpy_replicates(randomize, n):
    import qmcpy

    return np.stack([qmcpy.DigitalNetB2(4, randomize=randomize, seed=seed).gen_samples(n)
                     for seed in range(REPLICATES)])


def main(argv=None):
    from analysis.audit import audit_points, to_markdown

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default=None)
    args = parser.parse_args(argv)
    cards = []
    try:
        import mitsuba  # noqa: F401
        for name, claims in MITSUBA.items():
            n = N_ORTHOGONAL if name == "orthogonal" else N
            cards.append(to_markdown(audit_points(mitsuba_replicates(name, n), name=f"mitsuba {name}",
                                                  claims={**DEFAULTS, **claims})))
    except ImportError:
        print("audit_peers: mitsuba is not installed here (make bench-peers)", file=sys.stderr)
    try:
        import qmcpy  # noqa: F401
        for randomize, claims in QMCPY.items():
            cards.append(to_markdown(audit_points(qmcpy_replicates(randomize, N),
                                                  name=f"qmcpy DigitalNetB2 {randomize}",
                                                  claims={**DEFAULTS, **claims})))
    except ImportError:
        print("audit_peers: qmcpy is not installed here (pip install qmcpy)", file=sys.stderr)
    text = "\n".join(cards)
    if args.output:
        Path(args.output).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
