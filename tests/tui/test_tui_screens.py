"""Snapshot-style checks of the main screens at fixed terminal sizes, on the rendered
text (pytest-textual-snapshot's SVGs would pin colours and Textual's version too), plus
the plugins screen and the plot export."""

from __future__ import annotations

import importlib.util
import re
import sys

import pytest

from workbench.tui.app import TABS, make_app
from workbench.tui.export import MISSING

BRAILLE = {chr(c) for c in range(0x2801, 0x2900)}


SMALLEST = (80, 24)  # the smallest terminal the app is laid out for
SIZES = [(100, 30), SMALLEST]


def test_main_screens(case_dir, tui):
    app = make_app([case_dir], history_path=None)
    shots = {}

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.finish_runs(pilot)
        for size in SIZES:  # one session, resized: the same state at both sizes
            await pilot.resize_terminal(*size)
            for i, (tab, _) in enumerate(TABS):
                if size != SMALLEST and tab in ("output", "plugins"):
                    continue  # plain text panes: the smallest size is the test (saves time)
                await pilot.press(str(i + 1))
                await pilot.pause()
                shots[size, tab] = tui.screen_text(app)

    tui.drive(app, script, size=SIZES[0])
    for (size, tab), text in shots.items():
        width, height = size
        lines = text.splitlines()
        assert len(lines) == height and all(len(line) <= width for line in lines), (size, tab)
        assert lines[0].split() == ["1", "Cases", "2", "Edit", "3", "Runs", "4", "Results", "5", "Output",
                                    "6", "Plots", "7", "Plugins"], (size, tab)  # every tab fits
        assert "^p palette" in lines[-1], (size, tab)  # the footer names the command palette
    for size in SIZES:
        _check_screens({tab: text for (sz, tab), text in shots.items() if sz == size})


def _check_screens(shots):
    cases = shots["cases"]
    # file (whole, or cut with a mark to leave the name its room), kind
    assert re.search(r"example1_jupiter_rendezvous_start\.yaml  level 1|example1_jupiter_\S+…\s+level 1", cases)
    assert re.search(r"level 1 +converged 0.62853, 3 runs +NBODY Ex", cases)  # the name column is there
    assert "\n NBODY Example 1, start problem" in cases  # the highlighted case's name, in the detail
    assert "⏎ Open" in cases and "n New" in cases and "^r Run" in cases
    assert "converged 0.62853, 3 runs" in cases  # the last result of the case
    edit = shots["edit"]
    assert "Model" in edit and "integrator" in edit and "nbody-rk4" in edit and "error_test" in edit
    assert "✓ cases/example1_jupiter_rendezvous_start.yaml: ok" in edit
    runs = shots["runs"]
    assert "RUN  flag  N  ERROR" in runs and "#1 converged" in runs and "#1 converged  ·  done" in runs
    rows = [line.split()[:3] for line in runs.splitlines() if re.match(r"^ [123] +N +2 ", line)]
    assert rows == [["1", "N", "2"], ["2", "N", "2"], ["3", "N", "2"]]  # RUN, flag, switches
    results = shots["results"]
    assert "status: converged" in results and "payload ratio: 0.628527" in results
    assert "History of this case" in results
    plots = shots["plots"]
    assert "Trajectory (x-y plane)" in plots and "Mass" in plots and "time [d]" in plots
    assert sum(ch in BRAILLE for ch in plots) > 100  # curves drawn in braille dots
    if "output" in shots:
        assert "FIRST TRAJECTORY" in shots["output"] and "STEP= 0. + 0." in shots["output"]
        plugins = shots["plugins"]
        assert "forces" in plugins and "point-mass" in plugins and "controls" in plugins and "primer" in plugins


def test_plugins_screen_documents_options(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("7")
        await pilot.pause()
        tree = app.query_one("#plugin-tree")
        node = next(c for n in tree.root.children if n.data[1] == "solvers" for c in n.children
                    if "nbody-hybrid" in str(c.label))
        tree.move_cursor(node)
        await pilot.pause()
        return str(app.query_one("#plugin-doc").content)

    doc = tui.drive(app, script)
    assert doc.startswith("nbody-hybrid  (solver)")
    from workbench.registry import default_registry

    for opt in default_registry().get("solvers", "nbody-hybrid").options:
        assert opt.describe() in doc  # the lines `workbench plugins --describe` prints
    assert "NBODY's hybrid iterator" in doc  # the class documentation


def test_export_plots(case_dir, tui, tmp_path, monkeypatch):
    app = make_app([case_dir], history_path=None)
    out = {}

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.finish_runs(pilot)
        job = app.result_job
        with monkeypatch.context() as m:  # as if not installed; then matplotlib as it was before
            m.setitem(sys.modules, "matplotlib", None)
            assert app._export(job, str(tmp_path / "none"), "png") is None
            await pilot.pause()
            out["missing"] = str(app.screen.query_one("#error-message").content)
        # with the error still on top: the export finds the plots pane of the tabs' screen
        if importlib.util.find_spec("matplotlib"):
            out["paths"] = app._export(job, str(tmp_path / "plots"), "svg")
            await pilot.pause()
            if out["paths"] is None:  # the export's own error, for the assertion's message
                out["error"] = str(app.screen.query_one("#error-message").content)
        await pilot.press("escape")

    tui.drive(app, script)
    assert out["missing"] == MISSING and "pip install 'trajectory-workbench[plots]'" in MISSING
    if "paths" not in out:
        pytest.skip("matplotlib is not installed (the 'plots' extra)")
    assert out["paths"] is not None, out.get("error")
    names = sorted(p.name for p in out["paths"])
    assert names == [f"example1-jupiter-rendezvous-start-{n}.svg" for n in ("kappa", "mass", "trajectory")]
    assert all(p.stat().st_size > 5000 for p in out["paths"])
