"""A sampler from a registered name, ``module:function``, ``path/to/file.py:function``,
an installed package's entry point or a callable (`samplers.resolve` takes them all)."""

from __future__ import annotations

import samplers


def resolve_sampler(text):
    """(function, name, SamplerInfo or None): None for a bare callable, which the audit
    takes as it is, claiming nothing beyond the defaults."""
    if isinstance(text, str) and not text:
        raise TypeError(f"sampler must be a name, 'module:function' or 'file.py:function', got {text!r}")
    entry = samplers.resolve(text)
    return entry.function, entry.name, entry if entry.registered else None
