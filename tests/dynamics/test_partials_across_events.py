"""Integrated partials against central differences of whole flights, across every kind of
event the built-in plugins declare (engine switches and solar power breaks are checked in
tests/engine): the changes of the best fixed angle (eq. (50)), the breaks of an ALFCOE
table (eq. (41), a time event: no jump), a case event that ends a stage (its free end
time corrects the columns), and the atmospheric ascent of Example 4 (drag, p A_e loss,
specified steering relative to the rotating air, then the optimal nuclear stage).

Truth: central differences of whole flights with the same integrator (RK8(7) at rtol
1e-12, so that the differences are smooth); agreement to 1e-5 of each column's size, or
to the differences' round-off where the derivative is zero (the final mass against the
initial speed at a constant flow rate).
"""

import math
import sys
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

from workbench.case import load_case, loads_case
from workbench.case.model import PluginUse
from workbench.engine.flight import FlightModel

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "engine"))
from test_events_and_costates import EVENT_CASE  # noqa: E402
from test_thrust_programs import FIXED, TABLE  # noqa: E402
from differences import partials_and_differences  # noqa: E402

TIGHT = PluginUse("dp87", MappingProxyType({"rtol": 1e-12, "atol": 1e-12}))


def check(case, names, outputs, optimum_angle=False, rel=1e-5, steps=None):
    case = replace(case, integrator=TIGHT)
    model = FlightModel(case, optimum_angle=optimum_angle)
    inputs = dict(case.inputs)
    f, G, D = partials_and_differences(model, inputs, names, outputs, 1e-6, steps)
    for j, name in enumerate(names):
        h = (steps or {}).get(name, 1e-6 * abs(inputs[name]))
        col = D[:, j]
        for i, out in enumerate(outputs):
            size = max(abs(col[i]), abs(G[i, j]), 1e-300)
            # the differences' own round-off: the end values carry about 1e3 ulps after
            # thousands of steps (it is all they see of a derivative that is zero)
            noise = 1e3 * 2.2e-16 * abs(f.value(out)) / h
            assert abs(G[i, j] - col[i]) <= rel * size + noise, (out, name, G[i, j], col[i])
    return f


def test_across_fixed_angle_changes():
    f = check(loads_case(FIXED, "f.yaml"), ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x"],
              ["r", "v", "gamma", "theta", "mass"])
    assert len(f.event_records("fixed-angle")) >= 2 and f.switches == 2


def test_across_the_breaks_of_an_alfcoe_table():
    case = loads_case(TABLE.replace("REFERENCE", "velocity"), "t.yaml")
    f = check(case, ["initial.vy", "stage[1].thrust_to_weight", "stage[1].isp"], ["r", "v", "gamma", "theta", "mass"])
    assert len(f.event_records("table-break")) == 2


def test_across_an_event_that_ends_a_stage():
    """theta = 90 deg ends stage 1 (ENDX); the end time moves with the inputs, so the
    columns take the free-end-time correction S <- S - f (grad g . S) / g'."""
    text = EVENT_CASE.replace("INTEGRATOR", "dp87").replace(
        "EVENTS", "  - {quantity: theta, equals: 90 deg, action: end-stage}\n").replace(
        "      steering: optimal\n", "      steering: optimal\n    - duration: 100 d\n")
    f = check(loads_case(text, "e.yaml"), ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_m"],
              ["r", "v", "gamma", "theta", "mass"])
    assert len(f.stages) == 2 and f.events[0][1] == "theta"


def test_through_the_atmospheric_ascent_of_example4():
    """The elevation enters the Earth-fixed departure: its column crosses the atmospheric
    phase (drag through the 1962 atmosphere, p A_e, the thrust along V_r of the rotating
    air) and the optimal nuclear stage, where the costates start from the entry state."""
    case = load_case(ROOT / "cases" / "nbody" / "example4_nuclear_shuttle.yaml")
    f = check(case, ["earth_fixed.elevation", "psi0", "psi_dot0"], ["altitude", "v", "gamma", "mass"],
              optimum_angle=True, rel=1e-5, steps={"earth_fixed.elevation": math.radians(1e-5)})
    assert f.ok and f.events[0][1] == "gamma"
