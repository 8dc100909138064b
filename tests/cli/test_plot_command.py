"""``workbench plot RESULT.json`` and ``workbench run --plots DIR``: the TUI's figures as
files, from the results JSON alone (matplotlib, Agg). The commands run in their own
process: matplotlib stays out of the test process (the TUI's export test hides it)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from workbench.constants import AU


def _main(args):
    done = subprocess.run([sys.executable, "-m", "workbench", *args], capture_output=True, text=True)
    return done.returncode, done.stderr

CASES = Path(__file__).resolve().parents[2] / "cases" / "nbody"
PNG = b"\x89PNG\r\n\x1a\n"


def test_run_plots_and_plot_from_json(tmp_path):
    sweep = CASES / "example1_jupiter_rendezvous.yaml"
    out = tmp_path / "sweep.json"
    assert _main(["run", str(sweep), "--quiet", "--json", str(out), "--plots", str(tmp_path / "run")])[0] == 0
    made = sorted(p.name for p in (tmp_path / "run").iterdir())
    assert made == [f"example1-jupiter-rendezvous-{n}.png" for n in
                    ("criterion-1", "criterion-2", "criterion-3", "kappa", "mass", "trajectory")]
    data = json.loads(out.read_text())["plots"]
    final = data["tracks"][0]
    assert final["label"] == "converged" and final["targets"]["r"] == 7.778e11  # the case's last target.r
    assert abs(final["x"][-1] ** 2 + final["y"][-1] ** 2 - 7.778e11 ** 2) < (1e-4 * AU) * 2 * 7.778e11
    assert len(data["points"]["rows"]) == 8  # every solved point: swept quantities and criterion

    assert _main(["plot", str(out), "-o", str(tmp_path / "svg"), "--format", "svg", "--all"])[0] == 0
    files = sorted((tmp_path / "svg").iterdir())
    assert len(files) == 6 and all(f.read_text().lstrip().startswith("<?xml") for f in files)
    assert _main(["plot", str(out)])[0] == 0  # next to the JSON, PNG
    assert (tmp_path / "sweep-trajectory.png").read_bytes()[:8] == PNG


def test_plot_of_a_file_without_plot_data_says_so(tmp_path):
    bad = tmp_path / "old.json"
    bad.write_text('{"status": "converged"}')
    code, err = _main(["plot", str(bad)])
    assert code == 2 and err.startswith(f"error: {bad}: plots: no plot data")


def test_a_two_dimensional_grid_gets_a_contour_map(tmp_path):
    from workbench.case import loads_case
    from workbench.plots import specs
    from workbench.runners import run
    from workbench.tui.templates import render

    text = render("grid of independent points (Example 1)", "grid")
    case = loads_case(text, str(tmp_path / "grid.yaml"))
    result = run(case)
    assert result.converged and len(result.points) == 9
    grid = next(s for s in specs(case, result) if s.name == "criterion-map")
    x, y, z, label = grid.contour
    # the axes in display units (Isp in s, the travel angle in deg), the criterion per point
    assert sorted(set(x)) == [4500.0, 5000.0, 5500.0] and sorted(set(y)) == [137.0, 138.0, 139.0]
    assert list(z) == [p.payload_ratio for p in result.points] and label == "payload_ratio"
    (tmp_path / "grid.yaml").write_text(text)
    out = tmp_path / "grid.json"
    assert _main(["run", str(tmp_path / "grid.yaml"), "--quiet", "--json", str(out)])[0] == 0
    assert _main(["plot", str(out)])[0] == 0
    assert (tmp_path / "grid-criterion-map.png").read_bytes()[:8] == PNG
