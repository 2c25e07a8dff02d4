"""A sampler from a registered name, ``module:function``, ``path/to/file.py:function``
or an installed package's entry point (`samplers.info` resolves them all)."""

from __future__ import annotations


def resolve_sampler(text):
    """(function, name, SamplerInfo or None). A callable is taken as it is."""
    import samplers

    if callable(text):
        return text, getattr(text, "__name__", "sampler"), None
    if not isinstance(text, str) or not text:
        raise TypeError(f"sampler must be a name, 'module:function' or 'file.py:function', got {text!r}")
    entry = samplers.info(text)
    return entry.function, text, entry
