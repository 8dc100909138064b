"""NBODY Example 1 end to end: the multidimensional sweep of eq. (135) from the start
problem's targets to Jupiter's (TN D-7543, l. 1626-1822; inventory sec. 4.1).

"L<n>" is a line of the manual's OCR text (shared/seeds/000_1ee73e7971ef6708.txt).
"""

import json

import pytest

from workbench.runners import SweepPoint, run

# converged solution at l_s = 1, initial block of the final trajectory (L1782)
PRINTED_COSTATES = {
    "costate.lambda_v.x": 3.1028686,  # L1 (L1782)
    "costate.lambda_v.y": 4.7114164,  # L2 (L1782)
    "costate.lambda_r.x": 1.0313585e-6,  # L4 (L1782)
    "costate.lambda_r.y": 3.6009298e-7,  # L5 (L1782)
}


@pytest.fixture(scope="module")
def result(example1_sweep):
    points = []
    res = run(example1_sweep, observer=lambda e: points.append(e) if isinstance(e, SweepPoint) else None)
    res.observed = points
    return res


def test_converges_to_the_printed_solution(result):
    assert result.status == "converged", result.message
    h = result.headline()
    # C(866) = 7.7779999E+11 YIELDS C(437) = 0.5226778 (L1822)
    assert h["payload_ratio"] == pytest.approx(0.5226778, abs=5e-4)
    # RMASS = 522.67779 kg at arrival (L1814)
    assert h["final_mass"] == pytest.approx(522.67779, abs=0.5)
    # DELV = 31812.287 m/s (L1822; inventory sec. 4.1 [corr])
    assert h["delta_v"] == pytest.approx(31812.287, rel=1e-3)
    for name, printed in PRINTED_COSTATES.items():
        assert result.solution[name] == pytest.approx(printed, rel=2e-3), name


def test_reaches_the_sought_targets(result):
    # SVALUE = 7.778E11, 13062.5, 0, 133 (L1658): the last point is l_s = 1
    last = result.points[-1]
    assert last.homotopy == 1.0 and last.printed
    assert last.parameters["target.r"] == 7.778e11
    assert last.parameters["target.v"] == 13062.5
    assert result.achieved["r"] == pytest.approx(7.778e11, rel=2e-4)
    assert result.achieved["v"] == pytest.approx(13062.5, rel=2e-4)


def test_run_count_and_trajectories(result):
    # the 1974 program needed 25 runs (L1745-1769); integrated partials: one trajectory a run
    assert result.runs <= 40
    assert result.trajectories >= result.runs
    assert result.to_json()["timing"]["trajectories"] == result.trajectories


def test_points_start_at_l_s_0_and_climb(result):
    ls = [p.homotopy for p in result.points]
    assert ls[0] == 0.0 and ls[-1] == 1.0
    assert all(b > a for a, b in zip(ls, ls[1:]))
    assert all(p.converged for p in result.points)
    # the start point is the start problem: payload 0.6285279 (L1748)
    assert result.points[0].payload_ratio == pytest.approx(0.6285279, abs=5e-5)
    # every solution was reported as it came (its YIELDS line)
    assert [p.index for p in result.observed] == [p.index for p in result.points]


def test_weights_keep_their_initial_values(result):
    # inventory sec. 4.1: tau of the runs recomputes with w = (7.0528E11, 16570, 365, 138)
    import math
    w = result.setup["weights"]
    assert w[0] == pytest.approx(7.0528e11) and w[1] == pytest.approx(16570.0)
    assert w[2] == pytest.approx(math.radians(365.0)) and w[3] == pytest.approx(math.radians(138.0))


def test_json_and_csv(result, tmp_path):
    result.write_json(tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["mode"] == "sweep" and data["sweep"]["scheme"] == "multidimensional"
    assert len(data["points"]) == len(result.points)
    assert data["points"][-1]["parameters"]["target.gamma"] == {"value": 0.0, "unit": "deg"}
    assert data["criterion"]["name"] == "payload_ratio"
    result.write_csv(tmp_path / "r.csv")
    lines = (tmp_path / "r.csv").read_text().splitlines()
    assert len(lines) == len(result.points) + 1
    assert "target.r [m]" in lines[0] and "payload_ratio" in lines[0]


def test_cli_prints_yields_lines_and_writes_files(example1_sweep_path, tmp_path, capsys):
    from workbench.cli import main

    code = main(["run", str(example1_sweep_path), "--no-full", "--json", str(tmp_path / "r.json"),
                 "--csv", str(tmp_path / "r.csv")])
    out = capsys.readouterr().out
    assert code == 0
    yields = [line for line in out.splitlines() if " YIELDS payload_ratio = " in line]
    assert len(yields) == len(json.loads((tmp_path / "r.json").read_text())["points"])
    assert yields[-1].startswith("l_s = 1: target.r = 7.7780000E+11 m")
    assert (tmp_path / "r.csv").exists()
