"""Integrated partials G = dY/dX against central differences of whole flights, for every
kind of level-1 problem: NBODY's Examples 1-3 (polar rendezvous, the flyby with the launch
curve, the four transversality conditions (70a)-(70d) with the analytic capture of eqs.
(62), (86)) and the EPHEM cases with n-body perturbations, moving targets and
sphere-of-influence origin shifts. Example 4 (the launch vehicle through the atmosphere) has
the same check in tests/engine/test_launch_vehicle.py (measured here 3.7e-9 as well).

Each case is flown with the compiled RK8(7) at rtol 1e-12 (its own integrator's noise would
swamp the differences of NBODY's RK4 at EREF 1e-4); the differences use a relative step
of 1e-6 (1e-4 for the Mars rendezvous, whose integration noise at rtol 1e-12 needs the larger
step). Agreement: 1e-6 of each column's largest
entry; the worst column measured is in the comment of each case.
"""

from dataclasses import replace
from types import MappingProxyType

import numpy as np
import pytest

from workbench.case import load_case
from workbench.case.model import PluginUse
from workbench.registry import default_registry
from workbench.runners.level1 import build

from paths import NBODY_CASES

TIGHT = PluginUse("dp87", MappingProxyType({"rtol": 1e-12, "atol": 1e-12}))

# case file, relative step of the differences; measured worst column (G_int - G_fd)/max|G_fd|
CHECKS = [
    ("example1_jupiter_rendezvous_start.yaml", 1e-6),  # 8.6e-9; NOPT 2, polar end conditions (89)
    ("example2_solar_probe.yaml", 1e-6),  # 5.7e-7; NOPT 7, flyby (90), launch curve, alternative set
    ("example3_jupiter_capture.yaml", 1e-6),  # 5.3e-8; NOPT 7 + OPTC, OPTA, OPTVB1, OPTVB2 and the capture
    ("example3_jupiter_capture_level2.yaml", 1e-6),  # 7.0e-8; NOPT 3 (68a), capture: v, gamma of eq. (62)
    ("earth_mars_nbody_rendezvous.yaml", 1e-4),  # 8.9e-8; EPHEM, n-body at XMASS = 1, moving targets
    ("earth_jupiter_soi_shift.yaml", 1e-6),  # 1.7e-7; EPHEM target, three origin shifts
    ("earth_mars_nbody_rendezvous.yaml+epoch", 1e-4),  # 1.7e-7; the epoch an unknown (step 600 s)
]


@pytest.mark.parametrize("name,rel", CHECKS, ids=[c[0].replace(".yaml", "") for c in CHECKS])
def test_integrated_partials_match_finite_differences(name, rel):
    epoch = name.endswith("+epoch")  # the departure epoch instead of lambda_6: it moves the
    name = name.split("+")[0]  # start, the planets of the perturbations and the targets
    case = load_case(NBODY_CASES / name)
    vary = tuple(n if n != "costate.lambda_r.z" or not epoch else "epoch" for n in case.level1.vary)
    case = replace(case, integrator=TIGHT, level1=replace(case.level1, partials="auto", vary=vary))
    if name.startswith("earth_mars"):  # with the perturbations in (XMASS = 1)
        case = case.with_inputs(**{"forces.n-body.xmass": 1.0})
    model, problem, _ = build(case, default_registry())
    assert problem.integrated
    x = problem.x0()
    G = problem.evaluate(x, partials=True).G
    fd = np.zeros_like(G)
    for j in range(len(x)):
        h = 600.0 if problem.names[j] == "epoch" else rel * abs(x[j]) if x[j] else rel  # s
        up, dn = x.copy(), x.copy()
        up[j] += h
        dn[j] -= h
        fd[:, j] = (problem._fly(up)[1] - problem._fly(dn)[1]) / (2 * h)
    scale = np.abs(fd).max(axis=0)
    worst = np.abs(G - fd).max(axis=0) / scale
    assert (worst <= 1e-6).all(), dict(zip(problem.names, worst))
