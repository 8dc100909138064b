"""The three compiled integrators fly the same generated dynamics to the same trajectory.

Every NBODY example and every steering mode (optimal primer steering, specified angles
through the atmosphere, the ALFCOE table, the best of fixed angles, no thrust, solar power)
with nbody-rk4 at EREF 1e-10, DOP853 and RK8(7) at rtol 1e-12: final position, velocity,
mass and the number of engine switches agree. The fixed-angle case is the one on which
the first engine's scipy-based DOP853 drifted (it ended with "mass reached zero" and no
switch where the RK4 switched twice), because it re-implemented the events in Python.

Tolerances, measured: the largest position difference is 382 m on Example 2's 2.5
revolutions down to 0.1 AU (2.5e-8 of r), the largest mass difference 5e-7 kg; the bounds
below are about 4 times that. Example 4's near-vertical ascent through the atmosphere is
the hardest for the 4th-order RK4: 1.1 m and 1.6e-3 m/s from RK8(7) (1.5e-7 of r, 2.2e-7
of v), bounded at 5e-7.
"""

import sys
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest

from workbench.case import load_case, loads_case
from workbench.case.model import PluginUse
from workbench.engine.flight import FlightModel

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "engine"))
from test_thrust_programs import FIXED, TABLE  # noqa: E402

INTEGRATORS = [("nbody-rk4", {"eref": 1e-10}), ("dop853", {"rtol": 1e-12, "atol": 1e-12}),
               ("dp87", {"rtol": 1e-12, "atol": 1e-12})]

BALLISTIC = FIXED.replace("      steering: optimal\n      alpha_reference: circumferential\n"
                          "      fixed_angles: [0, 60, -60, 180]\n", "      steering: none\n")


def _cases():
    # every bundled case that gives its costates (a costates: auto case's are placeholders
    # until its level 1 has found them)
    paths = [p for p in sorted((ROOT / "cases" / "nbody").glob("*.yaml")) if "costates: auto" not in p.read_text()]
    out = [(p.name, lambda p=p: load_case(p)) for p in paths]
    out.append(("alfcoe table", lambda: loads_case(TABLE.replace("REFERENCE", "circumferential"), "t.yaml")))
    out.append(("fixed angles", lambda: loads_case(FIXED, "f.yaml")))
    out.append(("no thrust", lambda: loads_case(BALLISTIC, "b.yaml")))
    return out


@pytest.mark.parametrize("name,make", _cases(), ids=[c[0] for c in _cases()])
def test_the_three_integrators_agree(name, make):
    case = make()
    optimum_angle = case.level1 is not None and case.level1.preset in (3, 5, 7)
    flights = []
    for integ, opts in INTEGRATORS:
        c = replace(case, integrator=PluginUse(integ, MappingProxyType(opts)))
        f = FlightModel(c, optimum_angle=optimum_angle).fly(dict(c.inputs))
        assert f.ok, (integ, f.message)
        flights.append(f)
    ref = flights[-1]
    r = np.linalg.norm(ref.final_y[:3])
    v = np.linalg.norm(ref.final_y[3:6])
    rel = 5e-7 if name.startswith("example4") else 1e-7
    for f in flights[:-1]:
        assert f.switches == ref.switches
        assert f.final_t == pytest.approx(ref.final_t, abs=1e-6)  # s
        assert np.linalg.norm(f.final_y[:3] - ref.final_y[:3]) <= rel * r  # m
        assert np.linalg.norm(f.final_y[3:6] - ref.final_y[3:6]) <= rel * v  # m/s
        assert abs(f.final_mass - ref.final_mass) <= 2e-6  # kg
