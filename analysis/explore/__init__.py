"""The lecture in a browser: two samplers side by side on one scene (`samplab explore`).

`app` is the page as a Panel layout (a notebook shows it as it is, its JavaScript inline
in the output); `serve` serves it on a local port, every asset from the local server: no
CDN either way, so both work offline. Needs the ``[explore]``
extra (Panel, on Bokeh): ``pip install 'samplab[explore]'`` or ``make explore``.
The numbers on the page are the library's (`compute_side`, `what_changed`).
"""

from __future__ import annotations

import socket
import webbrowser

import raytrace

from ._compute import DEFAULTS, RESOLUTIONS, Side, compute_side, row_cells, scene_at, what_changed
from ._page import build

__all__ = ["DEFAULTS", "RESOLUTIONS", "Side", "app", "compute_side", "row_cells", "scene_at",
           "serve", "what_changed"]


def _panel():
    try:
        import panel  # the optional [explore] extra
    except ImportError:
        raise ImportError("the explorer needs Panel: pip install 'samplab[explore]' "
                          "(or make explore)") from None
    return panel


def app(scene=None, samplers=None, spp=None, strategy=None, seed=None, resolution=None, trials=None):
    """The explorer page as a Panel layout; the arguments set the widgets' first values
    (defaults: `DEFAULTS`).

    Examples
    --------
    >>> page = app(samplers=("uniform", "multijitter"), spp=16)   # doctest: +SKIP
    >>> page                                                      # doctest: +SKIP
    """
    pn = _panel()
    doc = pn.state.curdoc
    if doc is not None and doc.session_context is not None:
        pn.extension()                   # served: every asset from the local server
    else:
        # a notebook: Bokeh's and Panel's JavaScript and CSS inline in the output, not
        # from the public CDNs that pn.extension() names (blank offline, issue 36)
        pn.extension(inline=True)
    return build(scene, samplers, spp, strategy, seed, resolution, trials)


def serve(*, port=0, host="127.0.0.1", show=True, ready=None, **first):
    """Serve the explorer at http://HOST:PORT/ until interrupted (port 0: a free one);
    ``ready(url)`` is called once it listens; ``first`` are `app`'s arguments."""
    pn = _panel()
    raytrace.prefer_compiled(1 << 23)        # load the kernels once, before the first page
    if port == 0:
        with socket.socket() as probe:           # a free port, so the origin can be named
            probe.bind((host, 0))
            port = probe.getsockname()[1]
    origins = [f"{host}:{port}"] + ([f"localhost:{port}"] if host == "127.0.0.1" else [])
    server = pn.serve({"/": lambda: app(**first)}, port=port, address=host, show=False,
                      start=False, title="samplab explore", websocket_origin=origins,
                      threaded=False, verbose=False)
    url = f"http://{host}:{server.port}/"
    if ready is not None:
        ready(url)
    if show:
        server.io_loop.add_callback(webbrowser.open, url)
    server.start()
    server.io_loop.start()
