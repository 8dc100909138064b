"""Whole trajectories: NBODY's RK4 against the DOP853 reference, constants of motion,
integrated sensitivities against finite differences of whole flights.

Truth: scipy's DOP853 at rtol 1e-12 (an independent integrator and event locator);
two-body energy and angular momentum; eq. (68a)'s left side, a constant of the motion
in the two-body case (TN D-7543 l. 611-613).
"""

from dataclasses import replace
from types import MappingProxyType

import numpy as np
import pytest

from differences import partials_and_differences
from workbench.case.model import PluginUse
from workbench.engine.flight import FlightModel
from workbench.kernels.layout import ILR, ILV, IR, IV


def with_integrator(case, name, **options):
    return replace(case, integrator=PluginUse(name, MappingProxyType(options)))


def polar(flight):
    return {n: flight.value(n) for n in ("r", "v", "gamma", "theta", "mass")}


@pytest.fixture(scope="module")
def reference(example1):
    """Example 1's first trajectory with DOP853 at rtol 1e-12."""
    model = FlightModel(with_integrator(example1, "dop853", rtol=1e-12, atol=1e-12))
    return model.fly(dict(example1.inputs))


def test_rk4_converges_to_the_dop853_reference(example1, reference):
    ref = polar(reference)
    # the tightly integrated first trajectory of Example 1 (l. 1725 prints the
    # EREF = 1e-4 values: R 7.0643525e11 m, V 16280.684 m/s, m 631.66329 kg)
    assert ref["r"] == pytest.approx(7.064285e11, rel=2e-6)
    assert reference.switches == 2
    for eref, tol_m, tol_r in [(1e-4, 0.5, 5e-5), (1e-7, 0.002, 2e-7), (1e-9, 2e-5, 2e-9)]:
        f = FlightModel(with_integrator(example1, "nbody-rk4", eref=eref)).fly(dict(example1.inputs))
        got = polar(f)
        assert f.switches == 2
        assert abs(got["mass"] - ref["mass"]) < tol_m  # kg
        assert abs(got["r"] - ref["r"]) < tol_r * ref["r"]  # m
        assert abs(got["theta"] - ref["theta"]) < 20 * tol_r  # rad
    # switch times agree with the reference to 0.05 s at EREF = 1e-9
    sw_ref = reference.event_times("engine-switch")
    sw = f.event_times("engine-switch")
    assert len(sw) == 2
    assert np.allclose(sw, sw_ref, atol=0.05)


def test_rk4_reproduces_nbody_step_count_and_accuracy(example1):
    """With EREF = 1e-4 NBODY took 62 steps + 7 cutbacks on this trajectory (l. 1725),
    integrating the 150 equations of its analytic partials; our controller with the four
    sensitivity columns of NOPT = 2 lands within a few steps of that."""
    model = FlightModel(example1)
    f = model.fly(dict(example1.inputs), example1.level1.vary)
    assert 45 <= f.steps <= 80
    # printed arrival mass 631.66329 kg (l. 1727); the accurate value is 631.571 kg
    assert abs(f.final_mass - 631.66329) < 0.1


def ballistic(example1, alpha_free=False):
    st = replace(example1.stages[0], steering="none", thrust_input="none")
    case = replace(example1, stages=(st,), level1=None)
    inputs = dict(case.inputs)
    inputs["initial.vy"] = 33000.0  # an eccentric orbit, e = 0.23
    return case, inputs


def test_two_body_energy_and_angular_momentum(example1):
    from workbench.constants import MU_SUN

    case, inputs = ballistic(example1)
    f = FlightModel(with_integrator(case, "nbody-rk4", eref=1e-8)).fly(inputs)
    R, V = f.y[:, IR:IR + 3], f.y[:, IV:IV + 3]
    energy = 0.5 * np.sum(V * V, axis=1) - MU_SUN / np.linalg.norm(R, axis=1)
    h = np.cross(R, V)[:, 2]
    assert np.max(np.abs(energy - energy[0])) < 1e-8 * abs(energy[0])  # m^2/s^2
    assert np.max(np.abs(h - h[0])) < 1e-8 * abs(h[0])  # m^2/s


def test_eq_68a_is_a_constant_of_the_motion(example1):
    """lambda_1 v_y - lambda_2 v_x + lambda_4 y - lambda_5 x is constant in the two-body
    problem, through thrust and coast arcs and across the engine switches."""
    f = FlightModel(with_integrator(example1, "nbody-rk4", eref=1e-9)).fly(dict(example1.inputs))
    y = f.y
    c = (y[:, ILV] * y[:, IV + 1] - y[:, ILV + 1] * y[:, IV] + y[:, ILR] * y[:, IR + 1]
         - y[:, ILR + 1] * y[:, IR])
    size = np.max(np.abs(y[:, ILV] * y[:, IV + 1]))
    assert f.switches == 2
    assert np.max(np.abs(c - c[0])) < 1e-9 * size


@pytest.mark.parametrize("integrator", ["nbody-rk4", "dop853"])
def test_integrated_sensitivities_match_finite_differences(example1, integrator):
    """d(r, v, gamma, theta)/d(lambda_1, lambda_2, lambda_4, lambda_5) with the jumps at
    both engine switches (eq. (82)), against central differences of whole flights."""
    opts = {"eref": 1e-10} if integrator == "nbody-rk4" else {"rtol": 1e-12, "atol": 1e-12}
    case = with_integrator(example1, integrator, **opts)
    model = FlightModel(case)
    names = list(case.level1.vary)
    inputs = dict(case.inputs)
    outs = ["r", "v", "gamma", "theta", "mass"]
    _, G, D = partials_and_differences(model, inputs, names, outs, 1e-5)
    for j, name in enumerate(names):
        for i, out in enumerate(outs):
            fdv = D[i, j]
            scale = max(abs(fdv), abs(G[i, j]))
            assert abs(G[i, j] - fdv) <= 2e-4 * scale + 1e-12, (out, name, G[i, j], fdv)


@pytest.mark.parametrize("integrator", ["nbody-rk4", "dop853"])
def test_burning_all_the_mass_ends_the_flight_with_a_message(example1, integrator):
    """lambda_1 10 % high keeps the engine on until the propellant is gone (t = 289 d at
    4e-5 kg/s from 1000 kg); both integrators stop at the same time with a clear message."""
    inputs = dict(example1.inputs)
    inputs["costate.lambda_v.x"] *= 1.1
    f = FlightModel(with_integrator(example1, integrator)).fly(inputs)
    assert not f.ok
    assert "mass reached zero" in f.message
    assert f.final_t == pytest.approx(1000.0 / 4e-5 * (1 - 1e-4), rel=1e-4)
