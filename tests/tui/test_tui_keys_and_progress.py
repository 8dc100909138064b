"""Keys and focus (Esc leaves a field, the tab digits work outside text entry, the help
screen) and honest progress (the compiling state with a ticking clock, done at the end,
the newest run in view)."""

from __future__ import annotations

import threading

from textual.widgets import DataTable, Input, Select, Static, TabbedContent, TextArea

from workbench.tui import jobs
from workbench.tui.app import make_app
from workbench.tui.modals import HelpModal
from workbench.tui.panes.editor import CaseForm


def _tab(app) -> str:
    return app.query_one("#main", TabbedContent).active


def test_the_form_gaining_or_losing_the_focus_restyles_only_itself(case_dir, tui):
    """Esc from a field focuses the form, a tab key takes the focus away: each restyles the
    form and its scroll bars, not its some 280 widgets (Textual's default, 0.3 s a key), and a
    field marked invalid keeps its mark through both."""
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        form = app.query_one(CaseForm)
        assert len(list(form.walk_children())) > 200
        isp = form.control_for("vehicle.stages[1].isp")
        isp.focus()
        await pilot.press("end", "x")  # invalid text: held in the field, marked
        await pilot.pause()
        assert isp.has_class("-held")
        sizes = []
        real = app.stylesheet.update_nodes

        def counting(nodes, animate=False):
            nodes = list(nodes)
            sizes.append(len(nodes))
            return real(nodes, animate=animate)

        app.stylesheet.update_nodes = counting
        await pilot.press("escape")
        await pilot.pause()
        assert app.focused is form
        await pilot.press("4")
        await pilot.pause()
        assert _tab(app) == "results" and app.focused is not form
        assert sizes and max(sizes) < 40, sizes
        await pilot.press("2")
        await pilot.pause()
        # still marked after it lost the focus (Input's own -invalid class is reset on blur)
        assert isp.value == "5000 sx" and isp.has_class("-held")
        assert isp.styles.background != form.control_for("vehicle.stages[1].mass").styles.background

    tui.drive(app, script, size=(120, 35))


def test_escape_leaves_a_field_and_the_digits_switch_tabs(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        form = app.query_one(CaseForm)
        eref = form.control_for("level1.match.r")
        eref.focus()
        await pilot.press("end", "3")  # in a text field a digit is text
        await pilot.pause()
        assert _tab(app) == "edit" and eref.value.endswith("3")
        await pilot.press("backspace", "escape")
        await pilot.pause()
        assert not isinstance(app.focused, (Input, TextArea)) and eref.value == "7.0528e11 m"
        await pilot.press("4")  # now the digit is a tab key
        await pilot.pause()
        assert _tab(app) == "results"

        await pilot.press("2")
        await pilot.pause()
        choice = next(c for c in form.controls.values() if isinstance(c, Select))
        choice.focus()  # a closed choice is not text entry: digits stay tab keys
        await pilot.press("5")
        await pilot.pause()
        assert _tab(app) == "output"

        await pilot.press("2", "ctrl+t")  # the YAML editor: Esc leaves it too
        await pilot.pause()
        area = app.query_one("#yaml", TextArea)
        area.focus()
        await pilot.press("escape")
        await pilot.pause()
        assert app.focused is not area
        await pilot.press("escape", "6")
        await pilot.pause()
        assert _tab(app) == "plots"

        await pilot.press("f1")
        await pilot.pause()
        assert isinstance(app.screen, HelpModal)
        text = str(app.screen.query_one("#help-text", Static).content)
        assert "Esc" in text and "1-7" in text and "Ctrl+R" in text
        await pilot.press("escape")
        await pilot.pause()
        assert not isinstance(app.screen, HelpModal)

    tui.drive(app, script)


def test_the_footer_lists_the_keys(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        return tui.screen_text(app).splitlines()[-1]

    footer = tui.drive(app, script, size=(120, 35))
    assert "1-7 Tabs" in footer and "f1 Help" in footer and "^r Run" in footer


class GatedRunner:
    """The real runner, started only when the test opens the gate: until then the job is
    where a first compile would keep it, with no trajectory reported."""

    def __init__(self):
        self.gate = threading.Event()

    def __call__(self, case, registry, observer, should_stop):
        from workbench.runners import run

        self.gate.wait(60)
        return run(case, registry, observer, should_stop)


def test_compiling_state_ticks_then_done(case_dir, tui, monkeypatch):
    monkeypatch.setattr(jobs, "FIRST_RECORD", threading.Event())  # as in a freshly started app
    runner = GatedRunner()
    app = make_app([case_dir], history_path=None, runner=runner)

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await pilot.pause(0.3)
        label = app.query_one("#progress-label", Static)
        first = str(label.content)
        await pilot.pause(1.2)  # no record arrives meanwhile: the clock still ticks
        second = str(label.content)
        runner.gate.set()
        await tui.finish_runs(pilot)
        table = app.query_one("#jobs", DataTable)
        return first, second, str(label.content), [str(c) for c in table.get_row_at(0)]

    first, second, last, row = tui.drive(app, script)
    assert "compiling kernels (first run)" in first and "compiling kernels (first run)" in second
    assert first.rsplit("·", 1)[1] != second.rsplit("·", 1)[1]  # the elapsed time moved on
    assert "#1 converged  ·  done" in last
    assert row[1] == "converged" and row[2] == "done"


def test_the_runs_table_follows_the_newest_job(case_dir, tui, held_runner):
    app = make_app([case_dir], history_path=None, runner=held_runner)

    async def script(pilot):
        await pilot.press("enter", "ctrl+r")
        await tui.wait_until(pilot, held_runner.reached.is_set)
        for _ in range(6):  # more runs than the table had rows before
            await pilot.press("ctrl+r")
            await pilot.pause()
        table = app.query_one("#jobs", DataTable)
        at = table.cursor_row
        shown = table.scrollable_content_region.height
        held_runner.release()
        for job in app.jobs[1:]:
            job.cancel()
        await tui.finish_runs(pilot)
        return at, table.row_count, shown

    at, rows, shown = tui.drive(app, script, size=(80, 24))
    assert rows == 7 and at == 6  # the cursor (and the view) on the newest job
    assert shown >= 5  # at 80x24 the queue shows at least five jobs
