"""The render engine: what a render draws (`plan`: its groups of dimensions, each from
its sampler's pattern on the render's counter-based streams, or a generator per tile)
and the compiled kernels that trace it (`kernel`, `blocks`, `params`). It knows no
sampler: each group's points come from the `samplers.StreamPattern` of its sampler's
`samplers.CompiledForm`."""
