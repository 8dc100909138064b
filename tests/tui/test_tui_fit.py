"""Nothing clipped without a mark: the TUI's tables (Runs, the live summary, Results and
its history) size their columns from the cells; where the table is too narrow, numbers
switch to E-notation with fewer digits and text is cut with an ellipsis, at 80x24 and
120x35."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from workbench.tui.app import make_app
from workbench.tui.fit import (ELLIPSIS, MIN_DIGITS, column_widths, number_forms, shorten, wrap_header)

TABLES = ("#jobs", "#summary", "#values", "#history")
EXAMPLE1 = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"


def _half_unit(text: str) -> float:
    """Half a unit in the last digit written in a number's text (the rounding it may hide)."""
    mantissa, _, exponent = text.upper().partition("E")
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals)


def shown_faithfully(shown: str, raw: str) -> bool:
    """Whole; or the same number, rounded no further than its last shown digit; or cut and
    marked with an ellipsis."""
    if shown == raw:
        return True
    if shown.endswith(ELLIPSIS):
        return raw.startswith(shown[:-1])
    try:
        return abs(float(shown) - float(raw)) <= _half_unit(shown) * (1 + 1e-12)
    except ValueError:
        return False


@pytest.mark.parametrize("x", [1.0368e8, 7.778e11, -0.0102345, 6.2852790e-1, 3.0e-12, -4.3200001e7])
def test_every_shorter_form_is_the_number_rounded(x):
    """Each E-notation form keeps the value to within half a unit of its last digit (the
    bound is computed from the form's own text, not from how it was made)."""
    text = f"{x:.8E}"
    forms = number_forms(text)
    assert forms[0] == text and len(forms) > 1
    assert all(len(b) < len(a) for a, b in zip(forms, forms[1:]))
    for form in forms:
        assert abs(float(form) - x) <= _half_unit(form) * (1 + 1e-12), form
    assert len(forms[-1].upper().split("E")[0].lstrip("-").replace(".", "")) == MIN_DIGITS


def test_the_issues_numbers_are_never_cut_to_their_leading_digits():
    # the live summary once showed 1.0368E+08 as "1.03" and 7.778E+11 as "7.8"
    assert shorten("1.03680000E+08", 9) == "1.037E+08"
    assert shorten("7.77800000E+11", 8) == "7.78E+11"
    assert shorten("103680000.000000", 10) == "1.0368E+08"
    assert shorten("NBODY Example 1, start problem", 12) == "NBODY Examp" + ELLIPSIS
    assert shorten("converged", 9) == "converged"


def test_columns_shrink_widest_first_and_not_at_all_when_they_cannot_fit():
    headers = ["#", "Status", "Case"]
    rows = [["1", "converged", "NBODY Example 1, start problem (Jupiter-distance rendezvous, 500 days)"]]
    widths = column_widths(headers, rows, 50)
    assert sum(widths) + 2 * len(widths) == 50 and widths[:2] == [1, 9]  # the name gave the room
    many = [["-0.0102345"] * 20]
    assert column_widths([f"x{i}" for i in range(20)], many, 80) == [10] * 20  # whole: it scrolls


def test_headers_wrap_at_spaces_and_dots():
    assert wrap_header("costate.lambda_v.x\n[kg s/m]", 10) == "costate.\nlambda_v.x\n[kg s/m]"
    assert wrap_header("Payload ratio", 9) == "Payload\nratio"
    assert column_widths(["Payload ratio"], [["0.6285279"]], 11) == [9]  # (2 of the 11 are padding): it wraps


@pytest.fixture(scope="module")
def example1_tables(tmp_path_factory, tui):
    """Example 1 run once in the TUI, then every table read at 120x35 and at 80x24; a later
    record with a much wider error (1.0368E+08) and final radius (7.778E+11 m) is added to
    the live summary, as in the issue."""
    import asyncio
    import shutil

    folder = tmp_path_factory.mktemp("fit") / "cases"
    folder.mkdir()
    shutil.copy(EXAMPLE1, folder / EXAMPLE1.name)
    app = make_app([folder], history_path=None)
    seen = {}

    async def main():
        async with app.run_test(size=(120, 35)) as pilot:
            await pilot.pause()
            await pilot.press("enter", "ctrl+r")
            await tui.finish_runs(pilot)
            rec = app.jobs[0].records[-1]
            wide = dataclasses.replace(rec, run=rec.run + 1, error=1.0368e8, y={**rec.y, "r": 7.778e11})
            app.runs._add_record(wide)
            for size in ((120, 35), (80, 24)):
                await pilot.resize_terminal(*size)
                for tab, tables in (("3", ("#jobs", "#summary")), ("4", ("#values", "#history"))):
                    await pilot.press(tab)
                    await pilot.pause()
                    for name in tables:
                        t = app.query_one(name)
                        shown = [[str(c) for c in t.get_row_at(i)] for i in range(t.row_count)]
                        labels = [str(c.label) for c in t.columns.values()]
                        widths = [c.width for c in t.columns.values()]
                        seen[size, name] = (t.text_rows(), shown, t.headers, labels, widths, t.available())

    asyncio.run(main())
    return seen


@pytest.mark.parametrize("size", [(120, 35), (80, 24)])
@pytest.mark.parametrize("name", TABLES)
def test_every_cell_is_whole_rounded_or_marked(example1_tables, size, name):
    raw, shown, headers, labels, widths, available = example1_tables[size, name]
    assert raw and len(raw) == len(shown)
    for r, s in zip(raw, shown):
        for a, b in zip(r, s):
            assert shown_faithfully(b, a), (name, size, b, a)
    for header, label in zip(headers, labels):  # headers only wrap: the same words
        assert label.replace("\n", "").replace(" ", "") == header.replace("\n", "").replace(" ", "")
    least = column_widths(headers, raw, 0)  # (a width of 0 never fits: the whole cells)
    whole = sum(least) + 2 * len(least)
    if whole > available:
        fits = sum(widths) + 2 * len(widths) <= available
        assert fits or widths == least  # shortened to fit, or whole and scrolled sideways


def test_the_wide_later_record_is_shown_in_full_or_in_e_notation(example1_tables):
    for size in ((120, 35), (80, 24)):
        raw, shown, headers, *_ = example1_tables[size, "#summary"]
        error = headers.index("ERROR")
        r = [h.replace("\n", " ") for h in headers].index("r [m]")
        assert raw[-1][error] == "103680000.000000" and raw[-1][r] == "7.778E+11"
        assert math.isclose(float(shown[-1][error]), 1.0368e8, rel_tol=5e-3)
        assert shown[-1][r] == "7.778E+11"
