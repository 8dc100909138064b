"""The live one-line summary of ``workbench run`` at 80 and 120 columns: every number a
record prints (the cells of :func:`workbench.report.summary_row`) is in the table whole,
or cut with an ellipsis, never silently; where the table cannot fit, the records are
printed as plain lines that the terminal wraps."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from rich.console import Console

from workbench import cli, report
from workbench.case import load_case
from workbench.runners import run

CASES = Path(__file__).resolve().parents[2] / "cases" / "nbody"


@pytest.fixture(scope="module")
def records():
    out = {}
    for name in ("example1_jupiter_rendezvous_start.yaml", "example3_jupiter_capture.yaml"):
        out[name] = run(load_case(CASES / name)).records
    return out


def _render(table, width) -> str:
    console = Console(width=width, file=io.StringIO(), record=True, color_system=None, legacy_windows=False)
    console.print(table)
    return console.export_text()


@pytest.mark.parametrize("width", [80, 120])
@pytest.mark.parametrize("name", ["example1_jupiter_rendezvous_start.yaml", "example3_jupiter_capture.yaml"])
def test_live_table_keeps_every_number(records, name, width, monkeypatch, capsys):
    recs = records[name]
    table = cli._summary_table(recs[0], width)
    if table is not None:
        for rec in recs:
            table.add_row(*report.summary_row(rec))
        text = _render(table, width)
        lines = text.splitlines()
        assert max(map(len, lines)) <= width
        for rec in recs:
            cells = report.summary_row(rec)
            line = next(ln for ln in lines if ln.split()[:1] == [cells[0]])  # the row of this RUN
            shown = line.split()
            for cell in cells:
                assert cell in shown or any(s.endswith("…") and cell.startswith(s[:-1]) for s in shown), (cell, line)
        for h in report.summary_header(recs[0]):  # every header word, the flag column's included
            for word in h.split():
                assert word.split(".")[-1] in text, word
    else:  # plain lines: each record's cells, whole, in order
        monkeypatch.setenv("COLUMNS", str(width))
        monkeypatch.setattr(cli, "out", Console(highlight=False, soft_wrap=True, markup=False))
        assert cli.main(["run", str(CASES / name), "--no-full", "--quiet"]) in (0, 1)
        cli.out.print("  ".join(report.summary_header(recs[0])))
        for rec in recs:
            cli.out.print("  ".join(report.summary_row(rec)))
        printed = capsys.readouterr().out
        for rec in recs:
            assert "  ".join(report.summary_row(rec)) in printed


def test_the_table_is_used_where_it_fits(records):
    """At 120 columns Example 1's 13 columns fit as a table; at 80 they do not."""
    first = records["example1_jupiter_rendezvous_start.yaml"][0]
    assert cli._summary_table(first, 120) is not None
    assert cli._summary_table(first, 80) is None


@pytest.mark.parametrize("width", [80, 120])
def test_quantities_names_are_never_cut(width, monkeypatch, capsys):
    from workbench import quantities as Q

    monkeypatch.setenv("COLUMNS", str(width))
    monkeypatch.setattr(cli, "out", Console(highlight=False, soft_wrap=True, markup=False))
    assert cli.main(["quantities"]) == 0
    text = capsys.readouterr().out
    table = text.split("\naliases: ")[0].splitlines()
    assert max(map(len, table)) <= width
    names = {line.split()[0] for line in table[2:] if line[:1].strip()}
    assert {q.name for q in Q.all_quantities()} <= names  # every name whole, "stage[1]..." included
