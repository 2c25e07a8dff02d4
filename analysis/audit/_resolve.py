"""A sampler from a registered name, ``module:function`` or ``path/to/file.py:function``."""

from __future__ import annotations

import importlib
import importlib.util
import os


def resolve_sampler(text):
    """(function, name, SamplerInfo or None). A callable is taken as it is."""
    import samplers

    if callable(text):
        return text, getattr(text, "__name__", "sampler"), None
    if not isinstance(text, str) or not text:
        raise TypeError(f"sampler must be a name, 'module:function' or 'file.py:function', got {text!r}")
    if text in samplers.names():
        info = samplers.info(text)
        return info.function, text, info
    if ":" not in text:
        samplers.info(text)                   # the error that lists the valid names
    where, _, attr = text.rpartition(":")
    if where.endswith(".py"):
        if not os.path.isfile(where):
            raise ValueError(f"sampler: no such file {where!r}")
        spec = importlib.util.spec_from_file_location(os.path.splitext(os.path.basename(where))[0], where)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    else:
        try:
            module = importlib.import_module(where)
        except ImportError as exc:
            raise ValueError(f"sampler: cannot import module {where!r} ({exc})") from None
    fn = getattr(module, attr, None)
    if not callable(fn):
        raise ValueError(f"sampler: {where!r} has no function {attr!r}")
    return fn, text, None
