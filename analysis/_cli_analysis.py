"""``samplab periodogram``, ``samplab discrepancy`` and ``samplab convergence``."""

from __future__ import annotations

import json
import sys


def _ints(text):
    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"expected comma-separated integers, got {text!r}") from None
    if not values:
        raise ValueError(f"expected at least one integer, got {text!r}")
    return values


def add_commands(commands):
    per = commands.add_parser("periodogram", help="pattern, mean periodogram, radial "
                              "average and anisotropy of a sampler")
    per.add_argument("sampler")
    per.add_argument("--n", type=int, required=True)
    per.add_argument("--trials", type=int, default=64)
    per.add_argument("--k-max", type=int, default=None, help="default: 2 sqrt(n), at least 16")
    per.add_argument("--dims", default="0,1", help="two dimensions to project on, e.g. 0,2")
    per.add_argument("--seed", type=int, default=0)
    per.add_argument("-o", "--output", required=True, help="PNG file")
    per.add_argument("--data", default=None, help="also write P, radial average, anisotropy (.npz)")
    per.set_defaults(run=run_periodogram)

    dis = commands.add_parser("discrepancy", help="discrepancies of a sampler, mean and spread")
    dis.add_argument("sampler")
    dis.add_argument("--n", type=int, required=True)
    dis.add_argument("--trials", type=int, default=32)
    dis.add_argument("--dim", type=int, default=None)
    dis.add_argument("--seed", type=int, default=0)
    dis.add_argument("--format", choices=("markdown", "json"), default="markdown")
    dis.set_defaults(run=run_discrepancy)

    con = commands.add_parser("convergence", help="RMSE against n with fitted slopes")
    source = con.add_mutually_exclusive_group(required=True)
    source.add_argument("--integrand", help="a name from analysis.INTEGRANDS")
    source.add_argument("--scene", help="a built-in scene or scene file: pixel RMSE against "
                        "its exact reference")
    con.add_argument("--samplers", default="uniform,jittered,nrooks,multijitter,cmj,sobol",
                     help="names; integrands: NAME+pad for padded 2D groups; scenes: NAME "
                     "(shuffled), NAME+joint or NAME+identity")
    con.add_argument("--n", default=None, help="sample counts (default: 16..4096 in powers of "
                     "two for integrands, 4,16,64,256 spp for scenes)")
    con.add_argument("--trials", type=int, default=None,
                     help="default: 64 for integrands, 8 for scenes")
    con.add_argument("--seed", type=int, default=0)
    con.add_argument("-o", "--output", required=True, help="PNG chart")
    con.add_argument("--data", default=None, help="also write the curves and slopes (.json)")
    con.set_defaults(run=run_convergence)


def _check_output(path, suffix, option):
    if path is not None and not path.lower().endswith(suffix):
        raise ValueError(f"{option} must name a {suffix} file, got {path!r}")


def run_periodogram(args):
    import numpy as np

    import samplers
    from samplers import check_int

    from ._io import atomic_open
    from .plots import periodogram_figure
    from .spectrum import anisotropy, mean_periodogram, radial_average

    _check_output(args.output, ".png", "-o")
    _check_output(args.data, ".npz", "--data")
    info = samplers.info(args.sampler)
    n = check_int(args.n, "--n")
    check_int(args.trials, "--trials")
    dims = tuple(_ints(args.dims))
    k_max = args.k_max if args.k_max is not None else max(16, int(2 * np.sqrt(n)))
    dim = max(info.default_dim, max(dims) + 1)
    root = np.random.SeedSequence(args.seed)
    pattern_seed, mean_seed = root.spawn(2)
    mean_p = mean_periodogram(args.sampler, n, args.trials, k_max, rng=mean_seed, dims=dims, dim=dim)
    pattern = info.function(n, dim, rng=pattern_seed)[:, list(dims)]
    periodogram_figure(pattern, mean_p, f"{args.sampler}, n = {n}, {args.trials} trials, "
                       f"dims {dims}", args.output)
    if args.data:
        r, radial = radial_average(mean_p)
        _, decibels = anisotropy(mean_p)
        with atomic_open(args.data, "wb") as handle:
            np.savez(handle, periodogram=mean_p, r=r, radial=radial, anisotropy_db=decibels,
                     k_max=k_max, n=n, trials=args.trials)
    return 0


def run_discrepancy(args):
    import numpy as np

    import samplers
    from samplers import check_int

    from .discrepancy import discrepancies

    info = samplers.info(args.sampler)
    trials = check_int(args.trials, "--trials", minimum=2)
    dim = info.default_dim if args.dim is None else args.dim
    patterns = info.function(args.n, dim, rng=args.seed, batch=trials)
    table = [discrepancies(p) for p in patterns]
    summary = {k: {"mean": float(np.mean([t[k] for t in table])),
                   "std": float(np.std([t[k] for t in table], ddof=1))} for k in table[0]}
    if args.format == "json":
        print(json.dumps({"sampler": args.sampler, "n": args.n, "dim": dim, "trials": trials,
                          "seed": args.seed, "discrepancy": summary}))
        return 0
    print(f"{args.sampler}, n = {args.n}, dim = {dim}, {trials} patterns, seed {args.seed}")
    print("| discrepancy | mean | std |\n|---|---|---|")
    for name, s in summary.items():
        print(f"| {name} | {s['mean']:.6g} | {s['std']:.3g} |")
    return 0


def run_convergence(args):
    from ._io import atomic_open
    from .convergence import DEFAULT_COUNTS, convergence
    from .plots import convergence_figure

    _check_output(args.output, ".png", "-o")
    _check_output(args.data, ".json", "--data")
    specs = [s for s in args.samplers.split(",") if s]
    if args.scene is not None:
        from .convergence import DEFAULT_SCENE_COUNTS, scene_convergence
        counts = DEFAULT_SCENE_COUNTS if args.n is None else _ints(args.n)
        trials = 8 if args.trials is None else args.trials
        result = scene_convergence(args.scene, specs, counts, trials, rng=args.seed)
    else:
        counts = DEFAULT_COUNTS if args.n is None else _ints(args.n)
        trials = 64 if args.trials is None else args.trials
        result = convergence(args.integrand, specs, counts, trials, rng=args.seed)
    convergence_figure(result, args.output)
    if args.data:
        with atomic_open(args.data) as handle:
            json.dump(result, handle, indent=1)
    for spec, curve in result["samplers"].items():
        lo, hi = curve["slope_ci"]
        print(f"{spec:<16} slope {curve['slope']:+.3f}  95% CI [{lo:+.3f}, {hi:+.3f}]",
              file=sys.stdout)
    return 0
