"""Plots in the terminal (plotext, braille markers) of the shown result: the trajectory
in the plane with the target radius, kappa with thrust on/off, and mass against time.
The curves come from :mod:`workbench.tui.plotdata`, as the PNG/SVG export's do."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Grid

NAMES = ("trajectory", "kappa", "mass")

_COLORS = {"line": "cyan", "dashed": "orange", "dotted": "gray", "step": "green", "thin": "blue"}


class PlotsPane(Grid, can_focus=True):
    """The three plots; ``a`` switches a sweep's plots between the final trajectory and
    every solved point (each with its own target radius)."""

    BINDINGS = [Binding("a", "toggle_points", "All points / final"),
                Binding("ctrl+e", "app.export_plots", "Export")]  # the app's key, listed here

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.case = self.result = None
        self.points = "final"
        self.specs: list = []  # of plotdata.PlotSpec

    def show_result(self, case, result) -> None:
        from .. import plotdata  # numpy: loaded by the first result shown, not at start-up

        self.case, self.result = case, result
        self.show(plotdata.specs(case, result, self.points) if result is not None else [])

    def action_toggle_points(self) -> None:
        self.points = "all" if self.points == "final" else "final"
        self.show_result(self.case, self.result)
        self.app.notify(f"Plots: {'every solved point' if self.points == 'all' else 'the final trajectory'}")

    def compose(self) -> ComposeResult:
        # the plot widgets (and plotext) load the first time the pane is shown, not at start-up
        return iter(())

    async def on_show(self) -> None:
        if not self.children:
            from textual_plotext import PlotextPlot

            await self.mount(*(PlotextPlot(id=f"plot-{name}") for name in NAMES))
        self.show(self.specs)

    def on_resize(self) -> None:
        self.show(self.specs)  # the legend depends on the plots' size

    def show(self, specs: list) -> None:
        """Keep the specs and draw them (once the pane has been shown: its plots exist)."""
        self.specs = specs
        by_name = {s.name: s for s in specs}
        for name in NAMES if self.children else ():
            widget = self.query_one(f"#plot-{name}")
            # a legend covers the curves of a small plot: there the title names the lines
            draw(widget.plt, by_name.get(name), name, legend=widget.size.width >= 70)
            widget.refresh()


def draw(plt, spec, name: str, legend: bool = True) -> None:
    plt.clear_data()
    plt.clear_figure()
    if spec is None or not spec.series:
        plt.title(f"{name}: no result yet (Ctrl+R runs the open case)")
        return
    plt.title(spec.title)  # (small plots have no legend: it would cover the curves)
    plt.xlabel(spec.xlabel)
    plt.ylabel(spec.ylabel)
    for s in spec.series:
        color = _COLORS.get(s.style, "cyan")
        side = "right" if s.right else "left"
        # plotext draws every point: thin the first and dotted guides to keep them light
        step = 3 if s.style in ("dotted", "dashed") else 1
        plt.plot(list(s.x[::step]), list(s.y[::step]), marker="braille", color=color,
                 label=s.label if legend else None, yside=side)
    if spec.ylabel_right:
        plt.ylim(-0.1, 1.6, yside="right")
