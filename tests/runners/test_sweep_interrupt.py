"""An interrupted sweep keeps and writes every point solved so far (should_stop in the API,
Ctrl-C in the CLI)."""

import json
import os
import signal

from workbench.runners import SweepPoint, run


def _stop_after(n):
    seen = []

    def observer(event):
        if isinstance(event, SweepPoint):
            seen.append(event)

    return observer, (lambda: len(seen) >= n), seen


def test_should_stop_keeps_the_points(example1_sweep, tmp_path):
    observer, should_stop, seen = _stop_after(3)
    result = run(example1_sweep, observer=observer, should_stop=should_stop)
    assert result.status == "cancelled"
    assert len(result.points) == 3 and all(p.converged for p in result.points)
    assert [p.index for p in seen] == [0, 1, 2]
    # the result is the last point solved
    assert result.solution == result.points[-1].solution
    result.write_json(tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["status"] == "cancelled" and len(data["points"]) == 3
    result.write_csv(tmp_path / "r.csv")
    assert len((tmp_path / "r.csv").read_text().splitlines()) == 4


def test_ctrl_c_in_the_cli_writes_the_points(example1_sweep_path, tmp_path, monkeypatch, capsys):
    from workbench import report
    from workbench.cli import main

    original = report.yields_line
    calls = []

    def interrupting(pt):  # Ctrl-C right after the second solution is reported
        calls.append(pt)
        if len(calls) == 2:
            os.kill(os.getpid(), signal.SIGINT)
        return original(pt)

    monkeypatch.setattr(report, "yields_line", interrupting)
    previous = signal.getsignal(signal.SIGINT)
    code = main(["run", str(example1_sweep_path), "--no-full", "--json", str(tmp_path / "r.json")])
    assert signal.getsignal(signal.SIGINT) is previous  # the CLI restores the handler
    assert code == 130
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["status"] == "cancelled"
    assert len(data["points"]) == 2 and all(p["converged"] for p in data["points"])
    assert "interrupt" in capsys.readouterr().err


def test_grid_interrupted_keeps_finished_points(example1_start_text):
    from workbench.case import loads_case

    case = loads_case(example1_start_text.split("\noutput:")[0] + """
sweep:
  scheme: grid
  grid:
    stage[1].isp: [4800 s, 5000 s, 5200 s]
    target.theta: [137 deg, 138 deg, 139 deg]
  workers: 1
""", "grid.yaml")
    observer, should_stop, seen = _stop_after(4)
    result = run(case, observer=observer, should_stop=should_stop)
    assert result.status == "cancelled"
    assert 4 <= len(result.points) < 9
    assert {p.grid_index for p in result.points} == {p.grid_index for p in seen}
