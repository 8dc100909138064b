"""Level 2 (TN D-7543, l. 1139-1181) on problems with a known answer.

The ballistic problem of ``conftest.ellipse_text``: level 1 fixes the orbit's energy by the
starting speed, level 2 maximizes the final distance over the flight time. The optimum is
apoapsis (Kepler): t* = pi sqrt(a^3/mu) = 335.51 d, r* = 2a - r0 = 2 AU.
"""

import pytest

from workbench.constants import AU, MU_SUN
from workbench.runners import SweepNote, SweepPoint, run

UNIVARIATE = """
level2:
  vary:
    - {quantity: "stage[1].duration", perturbation: 1.0e-4}
  objective: r
  tolerance: 1.0e-10
"""


def test_univariate_finds_apoapsis(ellipse, apoapsis):
    t_half, r_max = apoapsis
    case = ellipse(UNIVARIATE)
    assert case.mode == "level2"
    events = []
    result = run(case, observer=events.append)
    assert result.status == "converged", result.message
    assert "eq. 134" in result.message
    # PERT2 = 1e-4 of 300 d sets the resolution in t: 0.03 d
    assert result.solution["stage[1].duration"] == pytest.approx(t_half, abs=0.1 * 86400)
    assert result.criterion["name"] == "r"
    assert result.criterion["value"] == pytest.approx(r_max, rel=1e-6)
    # level 1 re-solved at every Z: the energy target is met at the optimum
    assert result.achieved["energy"] == pytest.approx(-MU_SUN / (2 * 1.5 * AU), rel=1e-9)
    # each evaluation of Z is a point with its YIELDS line; Z is in the solution too
    points = [e for e in events if isinstance(e, SweepPoint)]
    assert points and all(p.kind == "level2" for p in points)
    assert len(points) == len(result.points)
    assert result.trajectories <= result.to_json()["timing"]["trajectories"]


def test_minimize_with_negative_tol2(ellipse, apoapsis):
    t_half = apoapsis[0]
    # TOL2 < 0 minimizes (l. 1520): from 500 d (after apoapsis) the distance falls to
    # periapsis, r0, after one period T = 2 t* = 671 d (bounds 400-800 d)
    case = ellipse("""
level2:
  vary:
    - {quantity: "stage[1].duration", perturbation: 1.0e-4, low: 400 d, high: 800 d}
  objective: r
  tolerance: -1.0e-10
""", days=500.0)
    result = run(case)
    assert result.status == "converged", result.message
    assert result.solution["stage[1].duration"] == pytest.approx(2 * t_half, abs=0.2 * 86400)
    assert result.criterion["value"] == pytest.approx(AU, rel=1e-6)


@pytest.mark.parametrize("method", ["Nelder-Mead", "SLSQP"])
def test_scipy_optimizers_with_bounds(ellipse, apoapsis, method):
    t_half, r_max = apoapsis
    # two variables, the flight time and the level-1 target energy (DESIRE as a level-2
    # variable, l. 1179), energy bounded above by a = 1.5 AU: r* = 2 AU at the bound
    e_high = -MU_SUN / (2 * 1.5 * AU)
    e_low = -MU_SUN / (2 * 1.1 * AU)
    case = ellipse(f"""
level2:
  vary:
    - stage[1].duration
    - {{quantity: target.energy, high: {e_high}, low: {e_low}, perturbation: 0.01}}
  objective: r
  tolerance: 1.0e-9
  optimizer: {{use: scipy-minimize, method: {method}}}
""", energy_a=1.3)
    result = run(case)
    assert result.status == "converged", result.message
    assert result.solution["target.energy"] == pytest.approx(e_high, rel=1e-9)
    assert result.solution["stage[1].duration"] == pytest.approx(t_half, rel=1e-3)
    assert result.criterion["value"] == pytest.approx(r_max, rel=1e-6)


def test_change_of_z_is_cut_back_above_error_0_3(example1_start_text):
    # l. 1153: a change of Z whose starting level-1 error exceeds 0.3 is reduced. Example 1's
    # start problem with its target radius as Z and PERT2 = 0.5: r -> 1.5 r gives an error
    # near 0.5 (eq. 93 with w = r-bar), so the first change is halved to 1.25 r.
    from workbench.case import loads_case

    text = example1_start_text.split("\noutput:")[0] + """
level2:
  vary:
    - {quantity: target.r, perturbation: 0.5}
  optimizer: {use: nbody-univariate, max_cycles: 1}
"""
    case = loads_case(text, "x.yaml")
    events = []
    result = run(case, observer=events.append)
    notes = [e.text for e in events if isinstance(e, SweepNote)]
    assert any("cut back" in n for n in notes)
    points = result.points
    r0 = 7.0528e11
    assert points[0].parameters["target.r"] == pytest.approx(r0)
    tried = [p.parameters["target.r"] for p in points[1:]]
    assert tried[0] == pytest.approx(1.25 * r0) or tried[0] == pytest.approx(1.125 * r0)
    assert all(p.start_error <= 0.3 for p in points[1:])
    assert result.trajectories <= case.level1.maxnum  # MAXNUM counts levels 1 and 2 together


def test_maxnum_counts_all_trajectories(ellipse):
    case = ellipse(UNIVARIATE.replace("  tolerance: 1.0e-10", "  tolerance: 1.0e-10\n  maxnum: 7"))
    result = run(case)
    assert result.status == "not-converged" and "MAXNUM = 7" in result.message
    assert result.trajectories == 7
    assert result.criterion  # the best solution so far is kept
