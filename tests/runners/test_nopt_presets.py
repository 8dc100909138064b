"""The optimum-angle and flyby presets NOPT 3, 4, 5 (Table IV, l. 3546-3562), the
alternative costate set as their first trajectory, a boundary-value problem starting at a
later stage (NBVP), and eq. (68b) in 3-D (NOPT 7).

Known answers by construction: fly from known costates, take the end state as the target,
start from perturbed costates and require the end conditions (and the costates) back.
Eq. (68a)/(68b) is a constant of the motion of the two-body problem (l. 611-615): a flight
started on it stays on it, which checks the costates it fixes.
"""

import math

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.kernels.layout import ILR, ILV, IR, IV
from workbench.runners import run

# Example 3's heliocentric flight without the vehicle model: solar power, 1200 days, the
# first guess's departure velocity (launch increment included) and LAMDA (l. 2262-2263)
BASE = """
name: preset
vehicle:
  electric: {solar: true}
  stages:
    - duration: 1200 d
      mass: 1000 kg
      isp: 3650 s
      thrust_to_weight: 3.73e-5
      steering: optimal
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [-793.97561 m/s, 33204.286 m/s, 0]
costates:
  lambda_v: [LV, 0]
  lambda_r: [1.710073e-7, -4.475807e-8, 0]
  lambda_m: 6.794272
level1:
  nopt: NOPT
  match: MATCH
  partials: PARTIALS
"""
TRUE_LV = (-0.2249511, 0.9743701)
ENDS = {3: ("r", "v", "gamma"), 4: ("r", "primer_over_lambda_m.x", "primer_over_lambda_m.y", "theta"),
        5: ("r", "primer_over_lambda_m.x", "primer_over_lambda_m.y")}


def text(nopt, lv, match, partials="auto"):
    return (BASE.replace("NOPT", str(nopt)).replace("LV", ", ".join(map(repr, lv)))
            .replace("MATCH", match).replace("PARTIALS", partials))


def targets(f, names):
    return "{" + ", ".join(f"{n}: {f.value(n)!r} rad" if n in ("gamma", "theta") else f"{n}: {f.value(n)!r}"
                           for n in names) + "}"


@pytest.mark.parametrize("partials", ["integrated", "finite-difference"])
@pytest.mark.parametrize("nopt", [3, 4, 5])
def test_presets_recover_a_known_trajectory(nopt, partials):
    names = ENDS[nopt]
    known = loads_case(text(nopt, TRUE_LV, "{" + ", ".join(f"{n}: 1" for n in names) + "}"), "k.yaml")
    assert known.level1.match[-1].quantity == names[-1]  # NOPT 4: theta is the 4th (l. 667)
    truth = FlightModel(known, optimum_angle=nopt in (3, 5)).fly(dict(known.inputs))
    assert truth.switches == 1
    start = (TRUE_LV[0] * 0.9998, TRUE_LV[1] * 1.0001)
    case = loads_case(text(nopt, start, targets(truth, names), partials), "p.yaml")
    expected_vary = ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x"] + \
        (["costate.lambda_r.y"] if nopt == 4 else [])
    assert list(case.level1.vary) == expected_vary
    result = run(case)
    assert result.status == "converged"
    assert result.setup["partials"] == partials
    f = result.final_flight
    assert f.value("r") == pytest.approx(truth.value("r"), rel=1e-4)
    if nopt in (3, 5):
        # eq. (68a) fixed lambda_5 at departure: l1 vy - l2 vx + l4 y - l5 x = 0
        y0 = f.y[0]
        h = y0[ILV] * y0[IV + 1] - y0[ILV + 1] * y0[IV] + y0[ILR] * y0[IR + 1] - y0[ILR + 1] * y0[IR]
        assert abs(h) < 1e-12 * abs(y0[ILR + 1] * y0[IR])
    # the costates (tolerance: tau < 1e-4 leaves the lambda scale loosely fixed)
    assert result.solution["costate.lambda_v.x"] == pytest.approx(TRUE_LV[0], rel=5e-3)


def test_flyby_targets_default_to_zero():
    """NOPT 4 and 5: (Lambda/lambda_m)_a = 0 (eq. (69)) are the default targets (l. 667)."""
    case = loads_case(text(5, TRUE_LV, "{r: 7.78e11 m}"), "f.yaml")
    assert [(m.quantity, m.target) for m in case.level1.match] == [
        ("r", 7.78e11), ("primer_over_lambda_m.x", 0.0), ("primer_over_lambda_m.y", 0.0)]
    assert [m.weight for m in case.level1.match] == [None, None, None]  # eq. (94): 1 for a 0 target


def test_alternative_set_starts_a_nopt3_iteration():
    """With the alternative set (eqs. (74)-(79)) NOPT 3 iterates LAMDA itself, started from
    the set's values (l. 689-690)."""
    alt = BASE.replace("""costates:
  lambda_v: [LV, 0]
  lambda_r: [1.710073e-7, -4.475807e-8, 0]
  lambda_m: 6.794272
""", """costates:
  psi0: PSI deg
  psi_dot0: 8.97e-6 deg/s
  kappa0: 29
""").replace("NOPT", "3").replace("PARTIALS", "auto\n  tolerance: 1.0e-8")
    known = loads_case(alt.replace("PSI", "103").replace("MATCH", "{r: 1, v: 1, gamma: 1}"), "k.yaml")
    truth = FlightModel(known, optimum_angle=True).fly(dict(known.inputs))
    case = loads_case(alt.replace("PSI", "103.02").replace("MATCH", targets(truth, ENDS[3])), "a.yaml")
    result = run(case)
    assert result.status == "converged"
    assert result.runs > 1
    lam = math.hypot(result.solution["costate.lambda_v.x"], result.solution["costate.lambda_v.y"])
    psi = math.degrees(math.atan2(result.solution["costate.lambda_v.y"], result.solution["costate.lambda_v.x"]))
    # r, v, gamma have two roots 0.2 % apart in the primer scale here (psi 103 and
    # 102.9932 deg, final masses 0.008 kg apart): either is a solution
    assert psi == pytest.approx(103.0, abs=1e-2)
    assert lam == pytest.approx(1.0, rel=3e-3)  # LAM = 1
    f = result.final_flight
    for n in ENDS[3]:
        assert f.value(n) == pytest.approx(truth.value(n), rel=1e-7)


TWO_STAGES = """
name: nbvp
vehicle:
  electric: {solar: true}
  stages:
    - duration: 100 d
      mass: 1000 kg
      isp: 3650 s
      thrust_to_weight: 3.73e-5
      steering: specified          # tangential thrust, alpha = 0
    - duration: 1100 d
      steering: optimal
      isp: 3650 s
      thrust_to_weight: 3.73e-5
initial_state:
  position: [1.49597893e11 m, 0, 0]
  velocity: [-793.97561 m/s, 33204.286 m/s, 0]
costates:
  lambda_v: [LV, 0]
  lambda_r: [-0.45e-7, 0.9e-7, 0]
  lambda_m: 36.0
level1:
  nopt: 2
  nbvp: 2
  match: MATCH
  partials: PARTIALS
"""


@pytest.mark.parametrize("partials", ["integrated", "finite-difference"])
def test_boundary_value_problem_from_stage_nbvp(partials):
    """NBVP = 2: the costates start with stage 2 (l. 1500); the polar rendezvous (NOPT 2)
    iterates them with the stage-1 trajectory fixed."""
    lv = (-0.45, 0.9)
    names = ("r", "v", "gamma", "theta")
    make = lambda lv_, match, part="auto": loads_case(  # noqa: E731
        TWO_STAGES.replace("LV", ", ".join(map(repr, lv_))).replace("MATCH", match).replace("PARTIALS", part),
        "n.yaml")
    known = make(lv, "{r: 1, v: 1, gamma: 1, theta: 1}")
    model = FlightModel(known)
    assert model.costate_stage == 2
    truth = model.fly(dict(known.inputs))
    assert np.all(truth.y[truth.t < 100 * 86400 - 1, ILV] == 0.0)  # no costates in stage 1
    assert truth.switches == 2  # on at 110.5 d, off at 228.3 d: the primer scale matters
    case = make((lv[0] * 1.0003, lv[1] * 0.9998), targets(truth, names), partials)
    result = run(case)
    assert result.status == "converged"
    assert result.final_flight.value("theta") == pytest.approx(truth.value("theta"), abs=1e-4)
    assert result.solution["costate.lambda_v.x"] == pytest.approx(lv[0], rel=5e-3)


def test_nbvp_must_be_an_optimal_stage():
    from workbench.errors import CaseError

    with pytest.raises(CaseError) as exc:
        loads_case(TWO_STAGES.replace("LV", "-0.45, 0.9").replace("MATCH", "{r: 1, v: 1, gamma: 1, theta: 1}")
                   .replace("PARTIALS", "auto").replace("nbvp: 2", "nbvp: 1"), "n.yaml")
    assert "level1.nbvp: expected the number of an optimally steered stage (the costates start there; " \
           "optimal: 2), got 1" in str(exc.value)


CASE3D = """
name: 3-D optimum travel angle
model: {dimensions: 3, integrator: {use: nbody-rk4, eref: 1.0e-8}}
vehicle:
  stages:
    - duration: 400 d
      mass: 1000 kg
      isp: 4000 s
      thrust_to_weight: 1.0e-4
      steering: optimal
initial_state:
  position: [1.49597893e11 m, 2.0e10 m, 1.0e9 m]
  velocity: [-3000 m/s, 29784.7 m/s, 900 m/s]
costates:
  lambda_v: [1.3, 4.4, 0]
  lambda_r: [1.07e-7, 0, 0]
  lambda_m: 30.0
level1:
  nopt: 7
  vary: ['costate.lambda_v.x']
  match: {r: 2.0e11 m}
"""


def test_eq_68b_fixes_lambda_3_5_6_and_is_a_constant_of_motion():
    """NOPT 7 in 3-D: (Lambda x V + Lambda_r x R) = 0 at departure fixes lambda_3, lambda_5,
    lambda_6 (l. 615, 673); the vector is a constant of the (two-body) motion with optimal
    thrust, so it is still zero on arrival."""
    case = loads_case(CASE3D, "3d.yaml")
    f = FlightModel(case, optimum_angle=True).fly(dict(case.inputs))
    assert f.ok

    def hvec(y):
        L, LR, R, V = y[ILV:ILV + 3], y[ILR:ILR + 3], y[IR:IR + 3], y[IV:IV + 3]
        return np.cross(L, V) + np.cross(LR, R), np.linalg.norm(L) * np.linalg.norm(V)

    h0, s0 = hvec(f.y[0])
    assert np.all(np.abs(h0) < 1e-12 * s0)
    assert f.y[0, ILV + 2] != 0.0 and f.y[0, ILR + 2] != 0.0  # lambda_3, lambda_6 were filled
    ha, sa = hvec(f.y[-1])
    assert np.all(np.abs(ha) < 1e-7 * sa)  # the integration error at EREF = 1e-8
