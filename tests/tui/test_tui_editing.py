"""Editing in the TUI: the generated form, validation with the CLI's messages, the YAML
editor, structural edits that keep comments, and save."""

from __future__ import annotations


from textual.widgets import Input, Static, TextArea

from workbench import cli
from workbench.options import Option
from workbench.registry import Registry
from workbench.runners.level1 import SolverOutcome
from workbench.tui.app import make_app
from workbench.tui.panes.editor import CaseForm

NAME = "example1_jupiter_rendezvous_start.yaml"


async def _type_into(pilot, control: Input, text: str) -> None:
    control.focus()
    control.value = ""  # a blank field is left alone until the field is left
    await pilot.press(*text)
    await pilot.pause()


def test_form_rejects_a_bad_target_with_the_cli_message(case_dir, tui, capsys):
    path = case_dir / NAME
    original = path.read_text()
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        form = app.query_one(CaseForm)
        target = form.control_for("level1.match.r")
        assert isinstance(target, Input) and target.value == "7.0528e11 m"
        assert "distance from the central body" in str(target.tooltip)

        await _type_into(pilot, target, "fast")
        message = str(target.tooltip)  # the loader's message for the text as typed
        assert message.startswith(f"{path}:") and "level1.match.r:" in message
        assert target.has_class("-held") and target.value == "fast"
        assert str(app.query_one("#validation", Static).content).startswith(f"✗ {message}")
        assert app.editor.error is None  # the case kept its last valid value
        assert "r: 7.0528e11 m" in app.query_one("#yaml", TextArea).text

        await pilot.press("ctrl+s")
        await pilot.pause()
        return message

    message = tui.drive(app, script)
    assert path.read_text() == original  # nothing changed: the bad text was not written
    # the message is the CLI's, word for word, for the file with the text as typed
    path.write_text(original.replace("    r: 7.0528e11 m\n", "    r: fast\n"))
    capsys.readouterr()
    assert cli.main(["validate", str(path)]) == 2
    assert capsys.readouterr().err.strip() == f"error: {message}"


def test_form_edit_then_save_writes_clean_yaml(case_dir, tui):
    path = case_dir / NAME
    original = path.read_text()
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        form = app.query_one(CaseForm)
        await _type_into(pilot, form.control_for("level1.match.theta.weight"), "360 deg")
        await _type_into(pilot, form.control_for("level1.solver.max_cutbacks"), "4")
        assert app.editor.error is None and app.editor.modified
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert not app.editor.modified

    tui.drive(app, script)
    saved = path.read_text()
    expected = original.replace("    theta: 138 deg\n", "    theta: {target: 138 deg, weight: 360 deg}\n")
    expected = expected.replace("    use: nbody-hybrid\n", "    use: nbody-hybrid\n    max_cutbacks: 4\n")
    assert saved == expected
    assert cli.main(["validate", str(path)]) == 0


def test_structural_edits_round_trip(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        original = app.editor.text
        form = app.query_one(CaseForm)
        add = next(b for b, a in form.actions.items() if a.op == "duplicate")
        form.query_one(f"#{add}").focus()  # keyboard first: focus and Enter
        await pilot.press("enter")
        await pilot.pause()
        assert app.editor.case is not None and len(app.editor.case.stages) == 2
        titles = [str(w.content) for w in form.query(".section-title")]
        assert "Stage 2" in titles
        remove = next(b for b, a in form.actions.items() if a.label == "Remove stage 2")
        form.query_one(f"#{remove}").focus()
        await pilot.press("enter")
        await pilot.pause()
        assert app.editor.text == original  # comments and layout intact

    tui.drive(app, script)


def test_yaml_editor_validates_as_you_type(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        await pilot.press("ctrl+t")  # Form <-> YAML
        area = app.query_one("#yaml", TextArea)
        row = next(i for i, line in enumerate(area.text.splitlines()) if line.startswith("  tolerance:"))
        area.focus()
        area.cursor_location = (row, len("  tolerance: 1.0e-4"))
        await pilot.press(*["backspace"] * len("1.0e-4"), *"tiny")
        await pilot.pause()
        assert str(app.editor.error).startswith(f"{app.editor.path}:{row + 1}: level1.tolerance: ")
        assert str(app.editor.error).endswith("got 'tiny'")
        assert area.language == "yaml"  # highlighted (tree-sitter YAML grammar installed)
        await pilot.press("ctrl+t")  # back to the form, rebuilt from the text
        await pilot.pause()
        control = app.query_one(CaseForm).control_for("level1.tolerance")
        assert control.value == "tiny" and control.has_class("-held")
        await pilot.press("f8")  # go to the error line
        await pilot.pause()
        assert area.cursor_location[0] == row

    tui.drive(app, script)


class DampedNewton:
    """A third-party solver: its options must appear in the form with no UI code."""

    description = "test solver"
    options = (Option("damping", float, 0.5, low=0.0, high=1.0, description="step factor"),)

    def __init__(self, damping=0.5):
        self.damping = damping

    def solve(self, problem, x0):
        ev = problem.evaluate(x0, partials=True, flag="N")
        return SolverOutcome(ev.tau < problem.spec.tolerance, "one step", ev)


def test_third_party_plugin_options_appear_in_the_form(case_dir, tui):
    registry = Registry(extra={"solvers": {"damped-newton": DampedNewton}})
    path = case_dir / NAME
    path.write_text(path.read_text().replace("use: nbody-hybrid", "use: damped-newton"))
    app = make_app([case_dir], registry=registry, history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        form = app.query_one(CaseForm)
        damping = form.control_for("level1.solver.damping")
        assert isinstance(damping, Input) and damping.placeholder == "0.5"
        assert "step factor" in str(damping.tooltip)
        await _type_into(pilot, damping, "2")
        assert str(damping.tooltip).endswith("level1.solver.damping: expected a value <= 1.0, got 2")
        assert damping.has_class("-held") and "damping" not in app.editor.text
        # switching the solver drops the options the new one does not declare
        use = form.control_for("level1.solver.use")
        use.value = "nbody-hybrid"
        await pilot.pause()
        assert "damping" not in app.editor.text and app.editor.error is None
        assert app.query_one(CaseForm).control_for("level1.solver.max_cutbacks") is not None

    tui.drive(app, script)
