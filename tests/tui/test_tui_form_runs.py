"""Editing and running through the form: a level-2 case, a sweep and an electric case,
each edited in the Edit tab's fields (the sections the form has today: model, stages,
initial state, costates, level 1, output; level2, sweep and vehicle.electric are not in
the form yet), saved, run with Ctrl+R, and checked against the manual's printed
results (TN D-7543) within tolerances in the quantities' units."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml

from workbench.tui.app import make_app
from workbench.tui.panes.editor import CaseForm

NBODY = Path(__file__).resolve().parents[2] / "cases" / "nbody"
CASES = ("example2_solar_probe.yaml", "example2_solar_probe_isp_sweep.yaml",
         "example3_jupiter_capture_level2.yaml")



def test_edit_and_run_electric_sweep_and_level2_through_the_form(case_dir, tui):
    for name in CASES:
        shutil.copy(NBODY / name, case_dir / name)
    app = make_app([case_dir], history_path=None)

    async def open_row(pilot, name):
        await pilot.press("escape", "1")
        table = app.query_one("#case-table")
        table.move_cursor(row=table.get_row_index(str(case_dir / name)))
        await pilot.press("enter")
        await pilot.pause()
        return app.query_one(CaseForm)

    async def type_into(pilot, control, text):
        control.focus()
        control.value = ""
        await pilot.pause()
        await pilot.press(*["space" if ch == " " else ch for ch in text])
        await pilot.pause()

    async def run_saved(pilot):
        await pilot.press("ctrl+s", "ctrl+r")
        await tui.finish_runs(pilot)
        return app.jobs[-1]

    async def script(pilot):
        out = {}
        # electric (Example 2, NOPT 7, launch curve): a negative costate typed key by key
        form = await open_row(pilot, CASES[0])
        await type_into(pilot, form.control_for("costates.psi0"), "-88.2 deg")
        assert app.editor.error is None
        out["electric"] = await run_saved(pilot)
        # the automatic sweep on Isp (Example 2): the level-1 tolerance edited
        form = await open_row(pilot, CASES[1])
        await type_into(pilot, form.control_for("level1.tolerance"), "2e-5")
        out["sweep"] = await run_saved(pilot)
        # level 2 (Example 3, l. 2503-2507): MAXNUM of levels 1 and 2 edited
        form = await open_row(pilot, CASES[2])
        await type_into(pilot, form.control_for("level1.maxnum"), "7000")
        assert not form.held
        out["level2"] = await run_saved(pilot)
        return out

    out = tui.drive(app, script, size=(120, 35))
    saved = {n: yaml.safe_load((case_dir / n).read_text()) for n in CASES}
    assert saved[CASES[0]]["costates"]["psi0"] == "-88.2 deg"
    assert float(saved[CASES[1]]["level1"]["tolerance"]) == 2e-5  # YAML 1.1 reads "2e-5" as text; the loader as 2e-5
    assert saved[CASES[2]]["level1"]["maxnum"] == 7000

    electric = out["electric"].result
    assert electric.converged
    # the manual's accurate optimum payload ratio 0.05638 (printed 0.056444), from a start 0.07 deg off
    assert abs(electric.final_flight.payload_ratio - 0.05638) < 5e-5

    sweep = out["sweep"].result
    assert sweep.converged and len([p for p in sweep.points if p.converged]) >= 3
    # the manual's payload ratio at Isp 4000 s: 0.052822 (this project: 0.052981, README)
    assert abs(sweep.points[-1].payload_ratio - 0.052822) < 3e-4
    assert abs(sweep.points[-1].parameters["stage[1].isp"] - 4000.0) < 1e-6  # s: the last value asked

    assert [out[k].path.name for k in ("electric", "sweep", "level2")] == list(CASES)
    assert out["level2"].case.mode == "level2", out["level2"].case.name
    level2 = out["level2"].result
    assert level2.converged
    # Isp 3100.2576 s and payload 0.04976 printed for the optimum (l. 2503-2507)
    isp = level2.solution["stage[1].isp"]  # s
    assert abs(isp - 3100.26) < 5.0  # s (this project: 3098.85)
    assert abs(level2.final_flight.payload_ratio - 0.04976) < 2e-5
