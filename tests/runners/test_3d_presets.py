"""3-D optimal steering beyond Table IV: the presets NOPT 2-4 in three dimensions, the 3-D
travel-angle condition eq. (68b) that fixes lambda_3, lambda_5, lambda_6 at departure, and
the polar and flyby end conditions (eqs. (89), (90)) with their integrated partials.

The 3-D problem is Example 3's optimum-angle rendezvous (NOPT 3 of its level-2 case, the
vehicle fixed) started 1 deg out of the ecliptic, from the converged costates of the 2-D
problem (l. 2503-2507)."""

from dataclasses import replace
from types import MappingProxyType

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.case.loader import preset_fill
from workbench.case.model import PluginUse
from workbench.registry import default_registry
from workbench.runners import run
from workbench.runners.level1 import build

from paths import NBODY_CASES


def _case_3d():
    s = (NBODY_CASES / "example3_jupiter_capture_level2.yaml").read_text()
    s = s[:s.index("level2:")].replace("  dimensions: 2", "  dimensions: 3")
    s = s.replace("  velocity: [0 m/s, 29765.2 m/s, 0 m/s]", "  velocity: [0 m/s, 29760.67 m/s, 519.47 m/s]")
    a, b = s.index("costates:"), s.index("level1:")
    s = s[:a] + ("costates:  # the 2-D problem's solution\n  lambda_v: [-0.18539333, 0.85805933, 0.0]\n"
                 "  lambda_r: [1.4918799e-07, -3.6887348e-08, 0.0]\n  lambda_m: 6.7942725\n\n") + s[b:]
    return loads_case(s, "ex3_3d.yaml")


def test_presets_in_three_dimensions():
    assert preset_fill(3, 3) == (["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x"],
                                 ["r", "v", "gamma"])
    assert preset_fill(2, 3)[1] == ["r", "v", "gamma", "theta", "z", "vz"] and len(preset_fill(2, 3)[0]) == 6
    assert preset_fill(4, 3)[1][1:4] == ["primer_over_lambda_m.x", "primer_over_lambda_m.y",
                                         "primer_over_lambda_m.z"]


def test_optimum_angle_rendezvous_in_3d_keeps_eq_68b():
    """Level 1 converges; eq. (68b), Lambda x V + Lambda_r x R = 0, holds at departure with
    the launch along the primer (eq. (58)), and, a constant of the motion about one point
    mass with the thrust along the primer (and the solar power's pull along R), at arrival
    too: 1e-9 of |Lambda| |V| with the RK8(7) at rtol 1e-12 (the case's RK4 at EREF 1e-5
    keeps it to 8e-7)."""
    case = _case_3d()
    r = run(case)
    assert r.status == "converged" and r.runs <= 4
    tight = replace(case, integrator=PluginUse("dp87", MappingProxyType({"rtol": 1e-12, "atol": 1e-12})))
    model, problem, _ = build(tight, default_registry())
    f = model.fly(problem.inputs(np.array(list(r.solution.values()))))
    for y in (f.y[0], f.y[-1]):
        R, V, Lv, Lr = y[0:3], y[3:6], y[7:10], y[10:13]
        c = np.cross(Lv, V) + np.cross(Lr, R)
        assert np.linalg.norm(c) < 1e-9 * np.linalg.norm(Lv) * np.linalg.norm(V)
    assert abs(f.y[0, 9]) > 0  # lambda_3 is set, out of the plane
    launch = f.y[0, 3:6] - np.array([0.0, 29760.67, 519.47])
    assert np.allclose(launch / np.linalg.norm(launch), f.y[0, 7:10] / np.linalg.norm(f.y[0, 7:10]), atol=1e-12)


def test_integrated_partials_of_the_3d_preset():
    case = replace(_case_3d(), integrator=PluginUse("dp87", MappingProxyType({"rtol": 1e-12, "atol": 1e-12})))
    model, problem, _ = build(case, default_registry())
    assert problem.integrated
    x = problem.x0()
    G = problem.evaluate(x, partials=True).G
    fd = np.zeros_like(G)
    for j in range(len(x)):
        h = 1e-6 * abs(x[j])
        up, dn = x.copy(), x.copy()
        up[j] += h
        dn[j] -= h
        fd[:, j] = (problem._fly(up)[1] - problem._fly(dn)[1]) / (2 * h)
    assert (np.abs(G - fd).max(axis=0) <= 1e-6 * np.abs(fd).max(axis=0)).all()


def test_nopt_5_stays_two_dimensional():
    from workbench.errors import CaseError

    text = _case_3d_text_with("  nopt: 5")
    with pytest.raises(CaseError, match="NOPT 5 is for 2-dimensional cases"):
        loads_case(text, "x.yaml")


def _case_3d_text_with(line):
    s = (NBODY_CASES / "example3_jupiter_capture_level2.yaml").read_text()
    s = s[:s.index("level2:")].replace("  dimensions: 2", "  dimensions: 3").replace("  nopt: 3", line)
    a, b = s.index("costates:"), s.index("level1:")
    return s[:a] + "costates:\n  lambda_v: [-0.18, 0.86, 0.0]\n  lambda_m: 6.8\n\n" + s[b:]
