"""The explorer's page (Panel on Bokeh): widgets, two sampler columns, the table.

Work runs off the page's event loop (an executor thread; the callback awaits it), and a
newer request replaces an older one: each change takes a new generation number, the
older computation stops before its next render chunk (`raytrace.cancellable`, a few ms
apart) and its results are dropped. The request is checked before any work, as
`samplab table` checks it (`check_request`, `check_sides`); an error of the user's
input is one line on the page, in place of the 'done' of the results still shown.
"""

from __future__ import annotations

import asyncio
import html
import itertools
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import raytrace
import samplers

from ..figures.style import error_palette
from ..table import Cancelled
from ._compute import (DEFAULTS, PERIODOGRAM_K, RESOLUTIONS, TABLE_COLUMNS, check_request,
                       check_sides, compute_side, request_notes, row_cells, scene_at, what_changed)

_executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="samplab-explore")
SIZE = 190                     # pixels of a plot's frame: both samplers fit 1280 x 720


def image_frame(columns, rows):
    """(width, height) of the render's and the error's frames for an image of
    ``columns`` x ``rows``: at least SIZE wide, and never fewer screen pixels than image
    pixels (a 256-pixel render in a 190-pixel frame would hide the very aliasing and
    noise the page is for); square pixels."""
    width = max(SIZE, columns)
    return width, max(1, round(width * rows / columns))


def _image_figure(title, palette, low, high, *, log=False, colour_bar=True):
    # Panel's Bokeh: the [explore] extra
    from bokeh.models import ColorBar, ColumnDataSource, LinearColorMapper, LogColorMapper
    from bokeh.plotting import figure  # Panel's Bokeh: the [explore] extra

    mapper = (LogColorMapper if log else LinearColorMapper)(palette=palette, low=low, high=high)
    source = ColumnDataSource({"image": [np.zeros((1, 1))], "dw": [1], "dh": [1]})
    fig = figure(title=title, frame_width=SIZE, frame_height=SIZE, toolbar_location=None,
                 x_range=(0, 1), y_range=(0, 1))
    fig.image(image="image", x=0, y=0, dw="dw", dh="dh", color_mapper=mapper, source=source)
    fig.axis.visible = False
    fig.grid.visible = False
    if colour_bar:
        fig.add_layout(ColorBar(color_mapper=mapper, width=10), "right")
    return fig, source, mapper


def _pattern_figure(title):
    from bokeh.models import ColumnDataSource  # Panel's Bokeh: the [explore] extra
    from bokeh.plotting import figure  # Panel's Bokeh: the [explore] extra

    fig = figure(title=title, frame_width=SIZE, frame_height=SIZE, toolbar_location=None,
                 x_range=(0, 1), y_range=(0, 1))
    lines = ColumnDataSource({"x0": [], "y0": [], "x1": [], "y1": [], "color": [], "width": []})
    points = ColumnDataSource({"x": [], "y": []})
    fig.segment("x0", "y0", "x1", "y1", source=lines, color="color", line_width="width")
    fig.scatter("x", "y", source=points, size=6, color="#c33")
    fig.grid.visible = False
    return fig, lines, points


class Column:
    """The pictures of one sampler: render, signed error, pattern with strata, periodogram."""

    def __init__(self, label, error_mapper=None):
        from bokeh.palettes import Greys256, Viridis256  # Panel's Bokeh: the [explore] extra

        # the figures' colour map (positive error red): Bokeh's RdBu11 runs blue to red,
        # reversed it had drawn positive error blue
        diverging = error_palette(255)
        self.label = label

        self.render, self.render_source, _ = _image_figure(f"{label}: render", Greys256, 0, 1)
        if error_mapper is None:
            self.error, self.error_source, self.error_mapper = _image_figure(
                f"{label}: render − exact", diverging, -0.1, 0.1)
        else:                                     # the other column's mapper: one colour scale
            from bokeh.models import ColorBar  # Panel's Bokeh: the [explore] extra

            self.error, self.error_source, _ = _image_figure(
                f"{label}: render − exact", diverging, -0.1, 0.1, colour_bar=False)
            self.error.renderers[0].glyph.color_mapper = error_mapper
            self.error.add_layout(ColorBar(color_mapper=error_mapper, width=10), "right")
            self.error_mapper = error_mapper
        self.pattern, self.lines, self.points = _pattern_figure(f"{label}: one pixel's samples")
        self.spectrum, self.spectrum_source, _ = _image_figure(
            f"{label}: mean periodogram", Viridis256, 0.01, 10.0, log=True)

    def figures(self):
        return [self.render, self.error, self.pattern, self.spectrum]

    def layout(self):
        import panel as pn  # the optional [explore] extra

        panes = [pn.pane.Bokeh(f) for f in self.figures()]
        return pn.Column(pn.Row(*panes[:2]), pn.Row(*panes[2:]))

    def show(self, side):
        rows, columns = side.render.shape
        aspect = {"dw": [1.0], "dh": [rows / columns]}
        width, height = image_frame(columns, rows)
        for fig in (self.render, self.error):        # square pixels
            fig.y_range.end = rows / columns
            fig.frame_width, fig.frame_height = width, height
        self.render.title.text = f"{self.label} {side.sampler}: render"
        self.error.title.text = f"{self.label}: render − exact"
        self.spectrum.title.text = f"{self.label}: mean periodogram"
        self.render_source.data = {"image": [np.flipud(np.clip(side.render, 0, 1))], **aspect}
        self.error_source.data = {"image": [np.flipud(side.error)], **aspect}
        spectrum = side.periodogram.copy()
        spectrum[PERIODOGRAM_K, PERIODOGRAM_K] = 1.0                # the DC term is n: masked
        self.spectrum_source.data = {"image": [np.clip(spectrum.T, 0.01, 10.0)], "dw": [1.0],
                                     "dh": [1.0]}
        n = len(side.pattern)
        cuts = []                      # Latin intervals light, the claimed grid dark
        if side.strata.latin and n <= 64:
            cuts += [(t, 0, t, 1, "#d5dae0", 1) for t in np.arange(1, n) / n]
            cuts += [(0, t, 1, t, "#d5dae0", 1) for t in np.arange(1, n) / n]
        cuts += [(t, 0, t, 1, "#35608a", 1.5) for t in np.arange(1, side.strata.columns) / side.strata.columns]
        cuts += [(0, t, 1, t, "#35608a", 1.5) for t in np.arange(1, side.strata.rows) / side.strata.rows]
        keys = ("x0", "y0", "x1", "y1", "color", "width")
        self.lines.data = dict(zip(keys, map(list, zip(*cuts)))) if cuts else {k: [] for k in keys}
        self.points.data = {"x": side.pattern[:, 0].tolist(), "y": side.pattern[:, 1].tolist()}
        self.pattern.title.text = (f"{self.label}: samples"
                                   + (f" ({side.strata.claim})" if side.strata.claim else ""))


def table_html(sides, uniform_row):
    head = "".join(f"<th>{html.escape(c)}</th>" for c in TABLE_COLUMNS)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row_cells(s.row, uniform_row))
                   + "</tr>" for s in sides)
    style = ("<style>.samplab-table td, .samplab-table th {padding: 2px 12px; text-align: right;"
             " border-bottom: 1px solid #ccc} .samplab-table {font-size: 15px;"
             " border-collapse: collapse}</style>")
    return (f'{style}<table class="samplab-table">'
            f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")


def build(scene=None, samplers=None, spp=None, strategy=None, seed=None, resolution=None,
          trials=None):
    """The explorer as a Panel layout (in a notebook, or served by `samplab explore`)."""
    import panel as pn  # the optional [explore] extra

    options = {**DEFAULTS, **{k: v for k, v in dict(
        scene=scene, samplers=samplers, spp=spp, strategy=strategy, seed=seed,
        resolution=resolution, trials=trials).items() if v is not None}}
    page = _Explorer(options)
    for widget in page.widgets:
        widget.param.watch(page.update, "value")
    header = pn.pane.HTML("<h2 style='margin:0'>samplab explore</h2>", height=30)
    controls = pn.Row(*page.widgets, sizing_mode="stretch_width")
    pictures = pn.Row(page.left.layout(), pn.Spacer(width=20), page.right.layout())
    layout = pn.Column(header, controls, pn.Row(page.table, pn.Column(page.changed, page.status)),
                       pictures, sizing_mode="stretch_width")
    pn.state.onload(page.update)
    layout._samplab_update = page.update   # for notebooks and tests: run one update now
    return layout


def _widgets(options):
    """The page's inputs: scene, samplers A and B, spp, strategy, seed, width, trials."""
    import panel as pn  # the optional [explore] extra
    names = samplers.names()
    # text boxes, not IntInput: its bounded number box kept 0, -4 or abc in view while
    # the page went on showing the old results as done; whatever is typed now reaches
    # the compute layer (check_request), and the page says what is wrong
    return [
        pn.widgets.AutocompleteInput(name="Scene (built-in or scene file)", value=options["scene"],
                                     options=raytrace.builtin_scenes(), restrict=False,
                                     min_characters=0, case_sensitive=False, width=260),
        pn.widgets.AutocompleteInput(name="Sampler A", value=options["samplers"][0],
                                     options=names, restrict=False, min_characters=0, width=160),
        pn.widgets.AutocompleteInput(name="Sampler B", value=options["samplers"][1],
                                     options=names, restrict=False, min_characters=0, width=160),
        pn.widgets.TextInput(name="spp", value=str(options["spp"]), width=90),
        pn.widgets.Select(name="Strategy", value=options["strategy"],
                          options=list(raytrace.STRATEGIES), width=110),
        pn.widgets.TextInput(name="Seed", value=str(options["seed"]), width=90),
        pn.widgets.Select(name="Width (px)", value=int(options["resolution"]),
                          options=list(RESOLUTIONS), width=100),
        pn.widgets.TextInput(name="Trials", value=str(options["trials"]), width=80),
    ]


class _Explorer:
    """The page's state: its inputs, the two columns, the table and status panes, and
    the number of the latest request (an older one's results are dropped)."""

    KEYS = ("scene", "left", "right", "spp", "strategy", "seed", "resolution", "trials")

    def __init__(self, options):
        import panel as pn  # the optional [explore] extra

        self.widgets = _widgets(options)
        self.left = Column("A")
        self.right = Column("B", error_mapper=self.left.error_mapper)
        self.status = pn.pane.HTML('<span class="samplab-status">computing...</span>', width=440)
        self.changed = pn.pane.HTML("", width=440, styles={"font-size": "15px"})
        self.table = pn.pane.HTML("", width=790)        # its ten columns, the engine last
        self.generation = itertools.count()
        self.latest = 0

    def request(self):
        values = dict(zip(self.KEYS, (w.value for w in self.widgets)))
        values["scene"] = values["scene"].strip()
        return values

    @staticmethod
    def prepare(request):
        """The request checked before any work, as `samplab table` checks it (scene
        file, typed numbers, cases, memory), and the page's notes on it."""
        request = check_request(request)
        scene = scene_at(request["scene"], request["resolution"])
        names = check_sides(scene, (request["left"], request["right"]), request["spp"],
                            request["strategy"], request["trials"], request["seed"])
        return request, scene, names, request_notes(scene, names, request["spp"],
                                                    request["trials"])

    def compute(self, request, scene, names, mine):
        def cancelled():
            return self.latest != mine
        sides = [compute_side(scene, name, request["spp"], request["strategy"], request["seed"],
                              request["trials"], cancelled=cancelled)
                 for name in names]
        uniform = next((s.row for s in sides if s.sampler == "uniform" and s.strategy == sides[0].strategy), None)
        if uniform is None:
            uniform = compute_side(scene, "uniform", request["spp"], sides[0].strategy,
                                   request["seed"], request["trials"], cancelled=cancelled).row
        return sides, uniform

    def _status(self, mine, text):
        self.status.object = f'<span class="samplab-status" data-request="{mine}">{text}</span>'

    def _failed(self, mine, exc):
        if self.latest == mine:
            message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            self.status.object = (f'<span class="samplab-error" data-request="{mine}" '
                                  f'style="color:#b00">{html.escape(message)}</span>')

    async def update(self, *_):
        import panel as pn  # the optional [explore] extra

        doc = pn.state.curdoc
        mine = next(self.generation) + 1
        self.latest = mine
        self._status(mine, "computing...")
        loop = asyncio.get_running_loop()
        try:
            # the checks too off the event loop (a case check draws a pixel's samples:
            # 0.7-1.1 s at 10**7 spp); an older request yields the thread within ms
            request, scene, names, notes = await loop.run_in_executor(_executor, self.prepare,
                                                                      self.request())
            if self.latest != mine:
                return
            if notes:
                self._status(mine, "computing..." + "".join(f"; {html.escape(n)}" for n in notes))
            sides, uniform = await loop.run_in_executor(_executor, self.compute, request, scene,
                                                        names, mine)
        except Cancelled:
            return
        except (ValueError, TypeError, OSError) as exc:
            return self._failed(mine, exc)     # the old results stay, no longer marked done
        if self.latest != mine:
            return                                       # a newer request replaced this one

        def apply():
            self._apply(mine, request, sides, uniform)
        # Bokeh models change only under the document's lock: on the next tick of a served
        # page, at once in a notebook
        if doc is not None and doc.session_context is not None:
            doc.add_next_tick_callback(apply)
        else:
            apply()

    def _apply(self, mine, request, sides, uniform):
        if self.latest != mine:
            return
        span = max(float(np.abs(s.error).max()) for s in sides) or 1.0
        self.left.error_mapper.update(low=-span, high=span)
        for column, side in zip((self.left, self.right), sides):
            column.show(side)
        self.changed.object = f'<span class="samplab-changed">{html.escape(what_changed(*sides))}</span>'
        self.table.object = table_html(sides, uniform)
        self.status.object = (f'<span class="samplab-status samplab-done" data-request="{mine}">'
                              f'done: {html.escape(request["scene"])}, '
                              f'{request["resolution"]} px wide, seed {request["seed"]}</span>')
