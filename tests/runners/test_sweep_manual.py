"""Manual sweeps (TN D-7543, l. 1190-1198): each point from the previous solution, the
third on from a linear extrapolation of X (and Z) of the two previous solutions."""

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.runners import run


def _case(start_text, sweep):
    return loads_case(start_text.split("\noutput:")[0] + "\n" + sweep, "manual.yaml")


def _first_records(result):
    """The first one-line record of each point (a point's runs are consecutive)."""
    out, k = [], 0
    for p in result.points:
        out.append(result.records[k])
        k += p.runs
    return out


def test_starts_and_linear_extrapolation(example1_start_text):
    case = _case(example1_start_text, """
sweep:
  scheme: manual
  quantity: target.theta
  values: [138.5 deg, 139 deg, 140 deg]
""")
    assert case.mode == "sweep"
    result = run(case)
    assert result.status == "converged", result.message
    assert [p.parameters["target.theta"] for p in result.points] == pytest.approx(
        np.radians([138.0, 138.5, 139.0, 140.0]))
    names = list(result.points[0].solution)
    X = [np.array([p.solution[n] for n in names]) for p in result.points]
    first = [np.array([r.x[n] for n in names]) for r in _first_records(result)]
    # point 1 is the case itself, from its own LAMDA (the start case's input)
    assert first[0] == pytest.approx([3.3431, 4.40876, 1.072e-6, 3.70e-7])
    # the second starts from the first's solution (l. 1194)
    assert first[1] == pytest.approx(X[0], rel=1e-12)
    # the third on: linear extrapolation in the sweep parameter (l. 1196)
    s = np.radians([138.0, 138.5, 139.0, 140.0])
    assert first[2] == pytest.approx(X[1] + (X[1] - X[0]) * (s[2] - s[1]) / (s[1] - s[0]), rel=1e-12)
    assert first[3] == pytest.approx(X[2] + (X[2] - X[1]) * (s[3] - s[2]) / (s[2] - s[1]), rel=1e-12)
    # the extrapolation starts closer than the previous solution would
    assert result.points[2].start_error < result.points[1].start_error * 2
    assert all(p.printed for p in result.points)  # output for every value of s (l. 1186)


def test_points_form_moves_several_quantities(example1_start_text):
    # later data sets change several parameters; a quantity a point omits keeps its value
    case = _case(example1_start_text, """
sweep:
  scheme: manual
  quantity: target.theta
  points:
    - {target.theta: 138.5 deg, target.r: 7.06e11 m}
    - {target.theta: 139 deg}
""")
    assert case.sweep.quantities == ("target.theta", "target.r")
    result = run(case)
    assert result.status == "converged", result.message
    assert [p.parameters["target.r"] for p in result.points] == [7.0528e11, 7.06e11, 7.06e11]
    assert result.achieved["r"] == pytest.approx(7.06e11, rel=1e-4)


def test_failed_step_stops_with_a_report(example1_start_text):
    case = _case(example1_start_text, """
sweep:
  scheme: manual
  quantity: target.theta
  values: [138.5 deg, 200 deg, 201 deg]
  falter_runs: 6
""")
    result = run(case)
    assert result.status == "not-converged"
    assert "manual sweep stopped at point 3 of 4" in result.message
    assert "target.theta = 200" in result.message
    assert [p.converged for p in result.points] == [True, True, False]
    # the result keeps the last converged point
    assert result.solution and result.achieved["theta"] == pytest.approx(np.radians(138.5), rel=1e-4)


def test_level2_at_each_point_extrapolates_z(ellipse, apoapsis):
    # manual sweeps cover level 2 (l. 1186): the apoapsis time t*(a) = pi sqrt(a^3/mu) at
    # each target energy; Z (the flight time) of the third point is extrapolated too
    from workbench.constants import AU, MU_SUN

    energies = [-MU_SUN / (2 * a * AU) for a in (1.5, 1.52, 1.56)]
    case = ellipse(f"""
level2:
  vary:
    - {{quantity: "stage[1].duration", perturbation: 1.0e-4}}
  objective: r
  tolerance: 1.0e-10
sweep:
  scheme: manual
  quantity: target.energy
  values: [{energies[1]}, {energies[2]}]
""")
    result = run(case)
    assert result.status == "converged", result.message
    sweep_points = [p for p in result.points if p.kind == "point"]
    assert len(sweep_points) == 3
    for p, a in zip(sweep_points, (1.5, 1.52, 1.56)):
        t_half = np.pi * np.sqrt((a * AU) ** 3 / MU_SUN)
        assert p.solution["stage[1].duration"] == pytest.approx(t_half, abs=0.15 * 86400)
        assert p.value == pytest.approx((2 * a - 1) * AU, rel=1e-6)
    # the third point's level 2 starts from Z extrapolated linearly in the energy
    l2 = [p for p in result.points if p.kind == "level2"]
    third = next(p for p in l2 if p.parameters and abs(p.targets["energy"] - energies[2]) < 1.0)
    z = [p.solution["stage[1].duration"] for p in sweep_points]
    expected = z[1] + (z[1] - z[0]) * (energies[2] - energies[1]) / (energies[1] - energies[0])
    assert third.parameters["stage[1].duration"] == pytest.approx(expected, rel=1e-9)
