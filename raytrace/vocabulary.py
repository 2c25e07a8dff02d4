"""The names a render takes, in one place and without numpy (the command line reads
them before it parses): how a sampler's dimensions are paired (`STRATEGIES`) and
which engine traces (`ENGINES`)."""

#: shuffled: pixel, lens and time stratified alone and paired at random (padding);
#: joint: one sampler over all dimensions; identity: paired in index order (the
#: correlation artefact)
STRATEGIES = ("shuffled", "joint", "identity")

#: auto: the compiled kernels where they serve and pay; numpy; numba
ENGINES = ("auto", "numpy", "numba")
