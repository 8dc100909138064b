"""SVG snapshots (pytest-textual-snapshot) of every tab at 80x24 and 120x35 with a bundled
case (NBODY Example 1's start problem) open in the editor. Not run: the Runs, Results and
Plots tabs hold clocks and dates; their run-time contents are checked as text in
test_tui_screens.py. Update with ``pytest tests/tui/test_tui_snapshots.py --snapshot-update``
after a deliberate layout change, and look at the report it writes."""

from __future__ import annotations

import pytest

from workbench.tui.app import TABS, make_app


@pytest.mark.parametrize("size", [(80, 24), (120, 35)], ids=["80x24", "120x35"])
@pytest.mark.parametrize("tab", [i + 1 for i in range(len(TABS))], ids=[t for t, _ in TABS])
def test_tab_snapshot(case_dir, snap_compare, tab, size):
    app = make_app([case_dir], history_path=None)

    async def open_case(pilot):
        await pilot.press("enter")  # open the case: the Edit tab's form
        await pilot.pause()
        await pilot.press("escape", str(tab))
        await pilot.pause()

    assert snap_compare(app, terminal_size=size, run_before=open_case)
