"""Safe editing through the form: whatever is typed into a number field, the document
keeps its structure and the file loads; text the loader rejects stays in the field,
marked, with the loader's message, and the file keeps its last valid value.

Each typed text is checked in the saved file, loaded back with the loader that
``workbench validate`` uses (the value the file must hold is the last one the loader
took: ``-5`` for a costate, the manual's 5000 s for an Isp, which must be > 0)."""

from __future__ import annotations

import yaml
from textual.widgets import Input, Static

from workbench.case import load_case
from workbench.tui.app import make_app
from workbench.tui.panes.editor import CaseForm

NAME = "example1_jupiter_rendezvous_start.yaml"


async def _type(pilot, control: Input, text: str) -> None:
    control.focus()
    control.value = ""
    await pilot.pause()
    if text:
        await pilot.press(*text)
    else:
        await pilot.press("enter")  # a blank field is applied when it is submitted or left
    await pilot.pause()


def _saved(path):
    """The saved file: loads with the case loader; its YAML data for the checks."""
    case = load_case(path)
    return case, yaml.safe_load(path.read_text())


def test_typing_into_number_fields_never_breaks_the_file(case_dir, tui):
    path = case_dir / NAME
    app = make_app([case_dir], history_path=None)
    seen = []

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        form = app.query_one(CaseForm)
        costate = form.control_for("costates.lambda_v[1]")
        isp = form.control_for("vehicle.stages[1].isp")
        line = app.query_one("#validation", Static)
        # (field, typed, value the file must hold afterwards, taken by the case?)
        steps = [(costate, "-5", -5, True), (costate, "-", -5, False), (costate, "1e", 1, False),
                 (costate, "abc", 1, False), (costate, "", 1, False),
                 (isp, "-5", "5000 s", False), (isp, "-", "5000 s", False),
                 (isp, "1e", 1, False),  # "1" (1 s) was taken on the way
                 (isp, "abc", 1, False), (isp, "4000", 4000, True),
                 (isp, "", 4000, False)]  # Isp is required: blank is not taken
        for control, typed, expected, taken in steps:
            await _type(pilot, control, typed)
            assert control.value == typed  # the text stays in the field, whatever happened to it
            await pilot.press("ctrl+s")
            await pilot.pause()
            case, data = _saved(path)  # the file always loads
            stage = data["vehicle"]["stages"][0]
            held = control.has_class("-held")
            if control is costate:
                assert data["costates"]["lambda_v"][0] == expected, typed
                assert len(data["costates"]["lambda_v"]) == 3  # no component shifted or added
            else:
                assert stage.get("isp", "absent") == expected, typed
            assert held is not taken, typed  # rejected text is marked
            if not taken:
                text = str(line.content)
                assert f"✗ {control.tooltip}" in text and "not written" in text, typed  # the loader's message
            seen.append((typed, text if not taken else "taken"))
        return seen

    seen = tui.drive(app, script)
    messages = dict(seen[5:])
    # the loader's own words for the Isp (the message ``workbench validate`` prints)
    assert "vehicle.stages[1].isp: expected a value > 0 s, got -5" in messages["-5"]
    assert "vehicle.stages[1].isp: missing required value (s)" in messages[""]


def test_a_leading_minus_in_psi0_is_written_as_a_number(case_dir, tui):
    """Example 2's psi0 = -88 deg typed key by key: the file never holds a list item."""
    src = tui_case = case_dir / "psi.yaml"
    text = (case_dir / NAME).read_text()
    start = text.index("costates:")
    end = text.index("\n\n", start)
    src.write_text(text[:start] + "costates:\n  psi0: 10 deg\n  psi_dot0: 0\n  kappa0: 1\n  kappa_dot0: 0\n"
                   "  lambda0: 1" + text[end:])
    app = make_app([tui_case], history_path=None)

    async def script(pilot):
        await pilot.press("enter")
        await pilot.pause()
        control = app.query_one(CaseForm).control_for("costates.psi0")
        control.focus()
        control.value = ""
        written = []
        for key in "-88 deg":
            await pilot.press("space" if key == " " else key)
            await pilot.pause()
            written.append(yaml.safe_load(app.editor.text)["costates"]["psi0"])
        return written

    written = tui.drive(app, script)
    assert all(not isinstance(w, (list, dict)) for w in written)
    assert written[-1] == "-88 deg" and written[0] == "10 deg"  # "-" alone was not taken
