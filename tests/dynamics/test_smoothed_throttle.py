"""The smoothed throttle of the homotopy (``primer-smoothed``).

Truth: the throttle maximizes u k - epsilon P(u) on [0, 1] (scipy's bounded scalar
minimizer, independent of the closed forms); the variational equations against central
differences of whole flights (DP8(7) at 1e-11, steps of 1e-5 canonical units); the
Hamiltonian H = Lambda_r.V + Lambda.g + |mdot0| (u kappa - epsilon P(u)) of the smoothed
problem is constant along any extremal of this autonomous problem (a check of the adjoint
equations with a continuous throttle); and epsilon -> 0 gives back the bang-bang flight.
"""

import math
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from wb_builtin.controls.smoothed import throttle_log, throttle_quadratic
from workbench.case import loads_case
from workbench.engine.canonical import CanonicalUnits
from workbench.engine.flight import FlightModel
from workbench.kernels.layout import IC, ILM, ILR, ILV, IM, IMD, P_MU

CASE = Path(__file__).resolve().parents[2] / "cases" / "rendezvous" / "earth_to_nea_3d.yaml"
COSTATES = """costates:
  lambda_v: [0.01, 0.02, 0.003]
  lambda_r: [1e-13, -2e-14, 3e-14]
  lambda_m: 1.0"""
PENALTY = {"log": lambda u: -math.log(u * (1.0 - u)), "quadratic": lambda u: u * u - u}


def throttle(law, k, eps, nu=1.0):
    p = np.array([eps, nu])
    fn = (throttle_log if law == "log" else throttle_quadratic).py_func
    return fn(0.0, np.zeros(17), p, 0, np.zeros(1, dtype=np.int64), 0, k)


@pytest.mark.parametrize("law", ["log", "quadratic"])
@pytest.mark.parametrize("k, eps", [(-3.0, 1.0), (-0.2, 1.0), (0.0, 0.3), (0.4, 1.0), (2.0, 0.5), (-1e-3, 1e-4),
                                    (5e-4, 1e-4)])
def test_the_throttle_maximizes_the_smoothed_hamiltonian(law, k, eps):
    u, du = throttle(law, k, eps)
    lo = 1e-15 if law == "log" else 0.0
    ref = minimize_scalar(lambda v: -(v * k - eps * PENALTY[law](v)), bounds=(lo, 1.0 - lo), method="bounded",
                          options={"xatol": 1e-12})
    assert u == pytest.approx(ref.x, abs=1e-7)
    h = 1e-7 * max(abs(k), eps)
    fd = (throttle(law, k + h, eps)[0] - throttle(law, k - h, eps)[0]) / (2 * h)
    assert du == pytest.approx(fd, rel=1e-5, abs=1e-9)


def test_the_throttle_tends_to_the_bang_bang_engine():
    for k in (-0.5, -1e-3, 1e-3, 0.5):
        u, _ = throttle("log", k, 1e-9)
        assert u == pytest.approx(1.0 if k > 0 else 0.0, abs=1e-5)
    assert throttle("log", 0.3, 0.0) == (1.0, 0.0)  # epsilon 0: the bang-bang law itself


@pytest.fixture(scope="module")
def smoothed():
    case = loads_case(CASE.read_text().replace("costates: auto", COSTATES), str(CASE))
    stage = replace(case.stages[0], smoothing="log")
    case = replace(case, stages=(stage,), inputs=MappingProxyType({**case.inputs, "smoothing.epsilon": 0.3}))
    return case, FlightModel(case)


def test_the_variational_equations_match_differences_of_flights(smoothed):
    case, model = smoothed
    inputs = dict(case.inputs)
    names = list(case.level1.vary) + ["costate.lambda_m"]
    flight = model.fly(inputs, names)
    assert flight.ok
    units = CanonicalUnits.of(model, inputs)
    for j, name in enumerate(names):
        h = 1e-5 * units.costate_unit(name)
        plus, minus = dict(inputs), dict(inputs)
        plus[name] += h
        minus[name] -= h
        fd = (model.fly(plus).y[-1] - model.fly(minus).y[-1]) / (2 * h)
        for a, b in ((0, 3), (3, 6), (6, 7), (7, 10), (10, 13), (13, 14)):  # R, V, m, Lambda, Lambda_r, lambda_m
            err = np.linalg.norm(fd[a:b] - flight.sens[a:b, j]) / np.linalg.norm(fd[a:b])
            assert err < 1e-4, (name, a, err)


def test_the_smoothed_hamiltonian_is_constant(smoothed):
    case, model = smoothed
    flight = model.fly(dict(case.inputs))
    mu, eps = float(flight.params[0][P_MU]), 0.3
    H = []
    for y in flight.y:
        R, V, L, LR = y[0:3], y[3:6], y[ILV:ILV + 3], y[ILR:ILR + 3]
        kappa = y[IC] * np.linalg.norm(L) / y[IM] - y[ILM]
        u, _ = throttle("log", kappa, eps)
        H.append(LR @ V - mu * (L @ R) / np.linalg.norm(R) ** 3 - y[IMD] * (u * kappa - eps * PENALTY["log"](u)))
    H = np.array(H)
    assert np.ptp(H) < 1e-8 * abs(H[0])
    assert 0.05 < np.ptp(flight.series("throttle")) < 1.0  # a throttle that does vary


def test_a_vanishing_epsilon_flies_the_bang_bang_trajectory(smoothed):
    """The same costates: epsilon 1e-8 against the primer's exact switches, to 1 g."""
    case, model = smoothed
    exact_case = replace(case, stages=(replace(case.stages[0], smoothing=""),))
    exact = FlightModel(exact_case).fly(dict(case.inputs))
    inputs = dict(case.inputs, **{"smoothing.epsilon": 1e-8})
    smooth = model.fly(inputs)
    assert exact.switches > 0 and smooth.switches == 0
    assert smooth.final_mass == pytest.approx(exact.final_mass, abs=1e-3)  # kg
