"""The case browser: create from a template, copy, rename; every file it writes is a
case ``workbench validate`` accepts."""

from __future__ import annotations

from textual.widgets import DataTable, Input

from workbench import cli
from workbench.tui.app import make_app
from workbench.tui.modals import FormModal

NAME = "example1_jupiter_rendezvous_start.yaml"


def _names(app):
    """The case names the browser lists (a name cut to fit ends in an ellipsis)."""
    table = app.query_one("#case-table", DataTable)
    names = []
    for i in range(table.row_count):
        cell = str(table.get_row_at(i)[3])
        key = table.coordinate_to_cell_key((i, 0)).row_key.value
        name = app.cases._entries[key].name
        assert cell == name or (cell.endswith("…") and name.startswith(cell[:-1])), (cell, name)
        names.append(name)
    return names


async def _answer(pilot, values: dict[int, str]):
    """Fill the open FormModal's fields by index and submit it with Enter."""
    modal = pilot.app.screen
    assert isinstance(modal, FormModal)
    for i, text in values.items():
        modal.query_one(f"#field-{i}", Input).value = text
    last = modal.query_one(f"#field-{len(modal.fields) - 1}", Input)
    last.focus()
    await pilot.press("enter")
    await pilot.pause()


def test_new_copy_rename(case_dir, tui, capsys):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        await pilot.press("n")  # new from a template (the first: level-1 rendezvous)
        await pilot.pause()
        await _answer(pilot, {0: "jupiter_500d.yaml", 1: "Jupiter in 500 days"})
        assert (case_dir / "jupiter_500d.yaml").exists()
        assert app.editor.path == case_dir / "jupiter_500d.yaml" and app.editor.error is None
        assert app.editor.case.name == "Jupiter in 500 days" and app.editor.case.mode == "level1"

        await pilot.press("1")  # back to the browser; the new case is selected
        assert "Jupiter in 500 days" in _names(app)
        await pilot.press("c")  # copy the selected case
        await pilot.pause()
        await _answer(pilot, {})  # defaults: <stem>_copy.yaml, "<name> (copy)"
        assert (case_dir / "jupiter_500d_copy.yaml").exists()

        await pilot.press("1", "f2")  # rename the copy (selected after the copy)
        await pilot.pause()
        await _answer(pilot, {0: "saturn.yaml", 1: "Saturn"})
        assert not (case_dir / "jupiter_500d_copy.yaml").exists()
        assert sorted(_names(app)) == ["Jupiter in 500 days",
                                       "NBODY Example 1, start problem (Jupiter-distance rendezvous, 500 days)",
                                       "Saturn"]

    tui.drive(app, script)
    copied = (case_dir / "saturn.yaml").read_text()
    assert copied == (case_dir / "jupiter_500d.yaml").read_text().replace(
        "name: Jupiter in 500 days", "name: Saturn")
    capsys.readouterr()
    assert cli.main(["validate", str(case_dir / "saturn.yaml"), str(case_dir / "jupiter_500d.yaml")]) == 0


def test_new_case_refuses_to_overwrite(case_dir, tui):
    app = make_app([case_dir], history_path=None)

    async def script(pilot):
        before = (case_dir / NAME).read_text()
        await pilot.press("n")
        await pilot.pause()
        await _answer(pilot, {0: NAME})
        await pilot.pause()
        assert (case_dir / NAME).read_text() == before
        assert "exists already" in str(app.screen.query_one("#error-message").content)
        await pilot.press("escape")

    tui.drive(app, script)


def test_the_bundled_cases_fit_beside_the_scroll_bar(tui):
    """The repository's cases/ (more rows than the table shows, so a vertical scroll bar)
    at 120x35 and 80x24: the columns fit the width beside the scroll bar, nothing scrolls
    sideways, and every name is whole or cut with an ellipsis."""
    from pathlib import Path

    app = make_app([Path(__file__).resolve().parents[2] / "cases"], history_path=None)

    async def script(pilot):
        for size in ((120, 35), (80, 24)):
            await pilot.resize_terminal(*size)
            await pilot.pause()
            table = app.query_one("#case-table", DataTable)
            assert table.row_count > table.size.height  # the scroll bar is there
            assert table.virtual_size.width <= table.scrollable_content_region.width, size
            assert len(_names(app)) == table.row_count

    tui.drive(app, script, size=(120, 35))
