"""The sampler families: one module per family, its numpy samplers and their compiled
forms and stream patterns (`samplers.CompiledForm`, `samplers.StreamPattern`), and
beside it, where it has compiled code, ``<family>_kernel.py`` (numba, imported only
when a compiled consumer asks for it):

- `stratified`: uniform, jittered, grid4d, N-rooks, multi-jittered;
- `cmj`: Kensler's correlated multi-jittered; `nqueens`: N-queens-like Latin sets;
- `pmj`: progressive multi-jittered (0, 2); `owen`: Owen-scrambled Sobol;
- `qmc`: scrambled Sobol and Halton; `lattice`: rank-1 lattices and Kronecker;
- `oa` (with `galois`): Bose's orthogonal arrays;
- `poisson` (with `poisson_kernel`): Poisson-disk dart throwing;
- `zsobol`, `bluenoise`: the screen samplers (`screen_kernel`).

What every family shares (the registry, the forms, the streams' words, validation,
padding, permutations) is the infrastructure one level up in `samplers`, and
`samplers.kernels` (the jit options, Philox, the pattern signature, the cache).
"""
