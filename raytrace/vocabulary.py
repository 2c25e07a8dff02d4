"""The names a render takes, in one place and without numpy (the command line reads
them before it parses): how a sampler's dimensions are paired (`STRATEGIES`, checked by
`check_strategy` wherever a strategy is given) and which engine traces (`ENGINES`)."""

#: shuffled: pixel, lens and time stratified alone and paired at random (padding);
#: joint: one sampler over all dimensions; identity: paired in index order (the
#: correlation artefact)
STRATEGIES = ("shuffled", "joint", "identity")
DEFAULT_STRATEGY = STRATEGIES[0]

#: auto: the compiled kernels where they serve and pay; numpy; numba
ENGINES = ("auto", "numpy", "numba")


def check_strategy(strategy, option="strategy", allowed=STRATEGIES, hint=""):
    """``strategy`` if it is one of ``allowed``, else ValueError naming ``option``, the
    value and the valid names (and ``hint``, what to use instead)."""
    if strategy not in allowed:
        raise ValueError(f"{option} must be one of {', '.join(allowed)}, got {strategy!r}{hint}")
    return strategy
