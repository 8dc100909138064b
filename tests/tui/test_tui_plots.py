"""The plots of a sweep draw each shown trajectory's own target: Example 1's
multidimensional sweep moves target.r from the start problem's 7.0528e11 m (4.7145 AU) to
Jupiter's 7.778e11 m (5.199 AU; both radii as the case files give them, from the manual's
Example 1), and its final trajectory ends on the second circle, not the first."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from workbench.constants import AU
from workbench.tui.app import make_app
from workbench.tui.panes.plots import PlotsPane

SWEEP = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous.yaml"


def _circles(spec):
    return {s.label: float(np.hypot(s.x[0], s.y[0])) for s in spec.series if s.label.startswith("target")}


def test_sweep_plots_draw_each_trajectorys_target(case_dir, tui):
    shutil.copy(SWEEP, case_dir / SWEEP.name)
    app = make_app([case_dir / SWEEP.name], history_path=None)

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.finish_runs(pilot)
        await pilot.press("6")
        await pilot.pause()
        pane = app.query_one(PlotsPane)
        final = pane.specs[0]
        await pilot.press("a")  # every solved point, each with its target
        await pilot.pause()
        return final, pane.specs[0], app.jobs[0].result

    final, every, result = tui.drive(app, script)
    assert result.converged and len(result.points) == 8
    circles = _circles(final)
    end = final.series[0]  # the converged trajectory, in AU
    r_end = math.hypot(end.x[-1], end.y[-1])
    assert abs(circles["target radius 5.199 AU"] - 7.778e11 / AU) < 1e-9
    assert abs(r_end - 7.778e11 / AU) < 1e-4  # it ends on its own target (1e-4 AU = 15 000 km)
    assert abs(circles["target (first) 4.715 AU"] - 7.0528e11 / AU) < 1e-9  # the first trajectory's
    lines = [s for s in every.series if s.label.startswith("point ")]
    assert len(lines) == 7  # the other seven solved points
    assert len(_circles(every)) > len(circles)  # and their targets between 4.71 and 5.20 AU
    assert all(4.71 < r < 5.2 for r in _circles(every).values())
