"""Runs in the TUI: Example 1 at level 1 through the same runner as the CLI, a live
summary, cancel keeping the best trajectory, and a queue of runs."""

from __future__ import annotations

from pathlib import Path

from textual.widgets import DataTable, Static

from workbench.tui.app import make_app

PAYLOAD_RATIO = 0.62853  # NBODY manual l. 1748 prints 0.6285279
PAYLOAD_TOL = 0.0002


def _cells(table: DataTable) -> list[list[str]]:
    return [[str(c) for c in table.get_row_at(i)] for i in range(table.row_count)]


def test_open_and_run_example1(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")  # open the highlighted case (Example 1, the only one)
        await pilot.pause()
        assert app.editor.path == case_dir / "example1_jupiter_rendezvous_start.yaml"
        assert app.query_one("#main").active == "edit"
        await pilot.press("ctrl+r")
        await tui.finish_runs(pilot)

        job = app.jobs[0]
        assert job.status == "converged"
        rows = _cells(app.query_one("#summary", DataTable))
        assert [r[0] for r in rows] == ["1", "2", "3"]  # RUN, as the manual numbers them
        assert all(r[1] == "N" for r in rows)  # linear correction throughout (flag N)
        header = [h.replace("\n", " ") for h in app.query_one("#summary").headers]  # as given, before wrapping
        assert header[:5] == ["RUN", "flag", "N", "ERROR", "TIME"]
        assert "r [m]" in header and "costate.lambda_v.x [kg s/m]" in header
        assert float(rows[-1][3]) < 1e-4  # converged error tau

        h = job.result.headline()
        assert abs(h["payload_ratio"] - PAYLOAD_RATIO) < PAYLOAD_TOL
        head = str(app.query_one("#result-head", Static).content)
        assert "status: converged" in head and f"payload ratio: {h['payload_ratio']:.7f}" in head
        values = _cells(app.query_one("#values", DataTable))
        by_name = {(r[0], r[1]): r for r in values}
        assert by_name[("r", "achieved")][4] == "m"
        assert by_name[("gamma", "achieved")][4] == "deg"
        assert by_name[("costate.lambda_v.x", "solution")][4] == "kg s/m"
        assert float(by_name[("theta", "achieved")][2]) == float(by_name[("theta", "achieved")][3]) == 138.0
        history = _cells(app.query_one("#history", DataTable))
        assert len(history) == 1 and history[0][1] == "converged" and history[0][4] == "3"
        lines = app.query_one("#output-pane").lines
        assert "FIRST TRAJECTORY" in lines and "CONVERGED TRAJECTORY" in lines
        assert any(line.startswith("PHASE 1 COMPLETED.") for line in lines)
        last = _cells(app.query_one("#case-table", DataTable))[0][2]
        assert last.startswith("converged") and "3 runs" in last

    tui.drive(app, script)


def test_cancel_keeps_the_best_trajectory(case_dir, tui, held_runner):
    app = make_app([case_dir], history_path=None, runner=held_runner)

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.wait_until(pilot, held_runner.reached.is_set)  # run 1 flown, worker held
        await pilot.pause()
        assert app.jobs[0].status == "running"
        await pilot.press("ctrl+g")  # cancel: the runner's should_stop is now true
        held_runner.release()
        await tui.finish_runs(pilot)

        job = app.jobs[0]
        assert job.status == "cancelled"
        assert job.result.final_flight is not None  # the best (here the first) trajectory is kept
        assert job.result.solution and job.result.runs == 1
        assert len(_cells(app.query_one("#summary", DataTable))) == 1
        head = str(app.query_one("#result-head", Static).content)
        assert "status: cancelled" in head and "payload ratio:" in head
        assert "BEST TRAJECTORY" in app.query_one("#output-pane").lines or \
            "FIRST TRAJECTORY" in app.query_one("#output-pane").lines

    tui.drive(app, script)


def test_runs_queue_one_after_another(case_dir, tui, held_runner):
    app = make_app([case_dir], history_path=None, runner=held_runner)

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.wait_until(pilot, held_runner.reached.is_set)
        await pilot.press("ctrl+r")  # a second run while the first is held
        await pilot.pause()
        assert [j.status for j in app.jobs] == ["running", "queued"]
        jobs = _cells(app.query_one("#jobs", DataTable))
        assert [r[1] for r in jobs] == ["running", "queued"]
        held_runner.release()
        await tui.finish_runs(pilot)
        assert [j.status for j in app.jobs] == ["converged", "converged"]
        first, second = app.jobs
        assert second.started >= first.ended  # one at a time, in order
        assert app.result_job is second

    tui.drive(app, script)


def test_invalid_case_does_not_run(case_dir, tui):
    path = case_dir / "broken.yaml"
    path.write_text(Path(case_dir / "example1_jupiter_rendezvous_start.yaml").read_text()
                    .replace("isp: 5000 s", "isp: -5 s"))
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        table = app.query_one("#case-table", DataTable)
        rows = _cells(table)
        assert [r[1] for r in rows] == ["invalid", "level 1"]  # sorted by file name: broken first
        await pilot.press("enter", "ctrl+r")
        await pilot.pause()
        assert app.jobs == []  # refused, with the loader's message as a notification
        messages = [n.message for n in app._notifications]
        assert any("vehicle.stages[1].isp: expected a value > 0 s, got '-5 s'" in m for m in messages)

    tui.drive(app, script)


def test_a_failing_run_shows_its_message_not_a_traceback(case_dir, tui):
    def broken(case, registry, observer, should_stop):
        raise RuntimeError("the plugin divided by zero")

    app = make_app([case_dir], history_path=None, runner=broken)

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.finish_runs(pilot)
        assert app.jobs[0].status == "failed"
        text = str(app.screen.query_one("#error-message", Static).content)
        assert text == "RuntimeError: the plugin divided by zero"
        await pilot.press("enter")  # OK closes the modal; the app goes on
        await pilot.pause()
        assert app.screen.query_one("#main") is not None

    tui.drive(app, script)


def test_commands_in_the_palette(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        return [c.title for c in app.get_system_commands(app.screen)]

    titles = tui.drive(app, script)
    for title in ("Run the open case", "Cancel the run", "Save the case", "Export plots",
                  "New case from a template", "Copy the case", "Rename the case", "Show Plots"):
        assert title in titles
