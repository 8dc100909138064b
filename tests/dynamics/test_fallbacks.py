"""The engine's compiled fallbacks for kernels a plugin does not give, and force options
as input quantities.

A force term with its acceleration only (bare_plugin.ExponentialDrag, registered as a
third-party plugin would be): the engine announces once that it differentiates the
acceleration, the composed Jacobian still equals central differences of the right-hand
side, the adjoints still equal -dH/dstate, and integrated partials through it equal
central differences of whole flights.
"""

import warnings

import numpy as np
import pytest

from bare_plugin import ExponentialDrag
from differences import central_difference, partials_and_differences
from dyn_helpers import ADJOINT_PAIRS, GEO, ILR, ILV, IM, IR, IV, NY, Stage, adjoint_step, case_text, dH
from workbench import quantities as Q
from workbench.case import loads_case
from workbench.dynamics import compose
from workbench.engine.flight import FlightModel
from workbench.registry import Registry

REGISTRY = Registry(extra={"forces": {"exponential-drag": ExponentialDrag}})
TEXT = case_text(GEO, ()).replace("    - use: point-mass\n      body: earth\n",
                                  "    - use: point-mass\n      body: earth\n    - use: exponential-drag\n"
                                  "      density: 1.0e-3 kg/m^3\n")
# the engine burns the whole stage (|lambda_v| c / m > lambda_m): the costates steer the flight
TEXT = TEXT.replace("lambda_m: 0.4", "lambda_m: 0.004")


def stage():
    case = loads_case(TEXT, "drag.yaml", REGISTRY)
    st = Stage.__new__(Stage)
    st.case = case
    st.sd = compose.Composer(case, REGISTRY).stage(case.stages[0])
    model = FlightModel(case, REGISTRY)
    st.y = model.initial_state(dict(case.inputs))
    st.p = st.sd.pack(dict(case.inputs), st.y)
    st.d = st.sd.discrete()
    st.m = st.sd.module
    st.m.initialize(0.0, st.y, st.p, st.d)
    st.w = np.zeros(st.m.WORK)
    return st, model


def test_a_missing_jacobian_is_announced_once_and_differentiated():
    compose._NOTICES_SHOWN.clear()
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        stage()
        stage()
    notices = [w for w in seen if issubclass(w.category, compose.DynamicsNotice)]
    assert len(notices) == 1
    assert "forces.exponential-drag: no Jacobian, central differences of the acceleration" in str(notices[0].message)
    st, _ = stage()
    y = st.y.copy()
    A = st.jacobian(y)
    columns = (IR, IR + 1, IV, IV + 2, IM, ILV, ILR)
    # each entry against itself or a tenth of the row's largest response to a relative change
    # of a state, whichever is larger: entries far below the row's scale are judged there
    row = np.max([np.abs(A[:, j] * y[j]) for j in columns], axis=0)
    for j in columns:
        h = 1e-6 * max(abs(y[j]), 1e-12)
        col = central_difference(st.rhs, y, j, h)
        for i in range(NY):
            size = max(abs(col[i]), abs(A[i, j]), 0.1 * row[i] / abs(y[j]), 1e-300)
            # the adjoint rows are -A^T lambda with A itself from differences: differences of
            # differences here, good to about 1e-3
            assert abs(A[i, j] - col[i]) <= (1e-4 if i < 7 else 1e-3) * size, (i, j, A[i, j], col[i])


def test_adjoints_through_the_fallback_are_minus_dH_dstate():
    st, _ = stage()
    y = st.y.copy()
    f = st.rhs(y)
    for s_slot, a_slot in ADJOINT_PAIRS:
        g = dH(st, y, s_slot, adjoint_step(y, s_slot))
        assert f[a_slot] == pytest.approx(-g, rel=1e-5, abs=1e-9 * max(abs(g), abs(f[a_slot]))), s_slot


def test_integrated_partials_through_the_fallback():
    _, model = stage()
    case = model.case
    names = ["costate.lambda_v.x", "costate.lambda_v.y", "initial.vx"]
    inputs = dict(case.inputs)
    outputs = ["r", "v", "gamma", "mass"]
    _, G, D = partials_and_differences(model, inputs, names, outputs, 1e-4)
    for j, name in enumerate(names):
        assert np.abs(G[:, j] - D[:, j]).max() <= 1e-5 * np.abs(D[:, j]).max() + 1e-12, name


def test_force_options_are_input_quantities():
    """Every float option of a force term is the input forces.<plugin>.<option> (SI, unit
    from the option), in the case's inputs, and a flight reads it there: a sweep, level 1
    or level 2 can vary it."""
    case = loads_case(TEXT, "drag.yaml", REGISTRY)
    q = Q.get("forces.oblate-earth.j2")
    assert q.kind == "input" and q.unit == "1" and q.scale == pytest.approx(1082.7e-6)
    assert case.inputs["forces.exponential-drag.scale_height"] == 60e3
    assert case.inputs["forces.point-mass.mu"] == pytest.approx(3.986e14, rel=1e-3)
    model = FlightModel(case, REGISTRY)
    base = dict(case.inputs)
    thin = dict(base, **{"forces.exponential-drag.density": 0.0})
    f_base, f_thin = model.fly(base), model.fly(thin)
    assert f_base.ok and f_thin.ok
    assert abs(f_base.value("v") - f_thin.value("v")) > 1e-3  # m/s: the drag is there, and can be removed
    sweep = TEXT + ("sweep:\n  scheme: manual\n  quantity: forces.exponential-drag.density\n"
                    "  values: [1.0e-3 kg/m^3, 2.0e-3 kg/m^3]\n")
    loads_case(sweep, "sweep.yaml", REGISTRY)  # a sweep may name it
