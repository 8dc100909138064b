"""Editing and running through the form alone: an electric case (a field of
``vehicle.electric``), a sweep (a field of ``sweep``) and a level-2 case (a field of
``level2``), besides a costate, the level-1 tolerance and MAXNUM, each typed into the Edit
tab's fields, the file read back after each save, run with Ctrl+R, and checked against the
manual's printed results (TN D-7543) within tolerances in the quantities' units. Each edit
keeps the problem the manual solved (a mass in other units, one more extrapolation point,
a looser level-2 tolerance), so the manual's figures still apply; the run's own case shows
that the edited value is what was flown."""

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

    async def run_saved(pilot, name):
        await pilot.press("ctrl+s")
        await pilot.pause()
        saved[name] = yaml.safe_load((case_dir / name).read_text())  # the file after the edits
        await pilot.press("ctrl+r")
        await tui.finish_runs(pilot)
        return app.jobs[-1]

    saved = {}

    async def script(pilot):
        out = {}
        # electric (Example 2, NOPT 7, launch curve): a negative costate typed key by key
        form = await open_row(pilot, CASES[0])
        await type_into(pilot, form.control_for("costates.psi0"), "-88.2 deg")
        # vehicle.electric: BOOSTM, the launch vehicle's payload, in tonnes (the same 15 500 kg)
        await type_into(pilot, form.control_for("vehicle.electric.reference_mass"), "15.5 t")
        assert app.editor.error is None
        out["electric"] = await run_saved(pilot, CASES[0])
        # the automatic sweep on Isp (Example 2): the level-1 tolerance, and the sweep's
        # MAXPTS 2 -> 3 (the linear extrapolation of the starting guesses through three points)
        form = await open_row(pilot, CASES[1])
        await type_into(pilot, form.control_for("level1.tolerance"), "2e-5")
        await type_into(pilot, form.control_for("sweep.fit_points"), "3")
        out["sweep"] = await run_saved(pilot, CASES[1])
        # level 2 (Example 3, l. 2503-2507): MAXNUM of level 1, and TOL2 1e-6 -> 2e-6
        form = await open_row(pilot, CASES[2])
        await type_into(pilot, form.control_for("level1.maxnum"), "7000")
        await type_into(pilot, form.control_for("level2.tolerance"), "2e-6")
        assert not form.held
        out["level2"] = await run_saved(pilot, CASES[2])
        return out

    out = tui.drive(app, script, size=(120, 35))
    assert saved[CASES[0]]["costates"]["psi0"] == "-88.2 deg"
    assert saved[CASES[0]]["vehicle"]["electric"]["reference_mass"] == "15.5 t"
    assert saved[CASES[0]]["vehicle"]["electric"]["alpha_ps"] == "30 kg/kW"  # its neighbours untouched
    assert float(saved[CASES[1]]["level1"]["tolerance"]) == 2e-5  # YAML 1.1 reads "2e-5" as text; the loader as 2e-5
    assert saved[CASES[1]]["sweep"]["fit_points"] == 3
    assert saved[CASES[1]]["sweep"]["values"] == ["3000 s", "3500 s", "4000 s"]
    assert saved[CASES[2]]["level1"]["maxnum"] == 7000
    assert float(saved[CASES[2]]["level2"]["tolerance"]) == 2e-6
    assert len(saved[CASES[2]]["level2"]["vary"]) == 4  # the list beside it kept whole
    # what was flown: the edited values, as the loader reads them (SI)
    assert out["electric"].case.inputs["electric.reference_mass"] == 15500.0  # kg
    assert out["sweep"].case.sweep.fit_points == 3
    assert out["level2"].case.level2.tolerance == 2e-6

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
