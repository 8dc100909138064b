"""The ``level2:`` and ``sweep:`` sections of case files: modes, defaults and messages that
name file, line, key path, the bad value and what is allowed."""

import math

import pytest

from workbench.case import loads_case
from workbench.errors import CaseError


def _load(start_text, extra):
    return loads_case(start_text.split("\noutput:")[0] + "\n" + extra, "cases/x.yaml")


def test_modes_and_defaults(example1_start_text, example1_sweep):
    assert _load(example1_start_text, "").mode == "level1"
    l2 = _load(example1_start_text, "level2:\n  vary:\n    - stage[1].isp\n")
    assert l2.mode == "level2"
    spec = l2.level2
    assert spec.objective == "payload_ratio"  # IBB default: payload (l. 1519)
    assert spec.tolerance == 1e-3 and spec.maximize  # TOL2 default 0.001 (l. 1520)
    assert spec.vary[0].perturbation == 1e-3  # PERT2 default 0.001 (l. 1522)
    assert spec.optimizer.name == "nbody-univariate"
    sw = example1_sweep.sweep
    assert example1_sweep.mode == "sweep" and sw.scheme == "multidimensional"
    assert sw.quantities == ("target.r", "target.v", "target.gamma", "target.theta")
    assert sw.values[0] == pytest.approx((7.778e11, 13062.5, 0.0, math.radians(133.0)))
    assert (sw.target_error, sw.max_error, sw.fit_order, sw.fit_points) == (0.1, 0.3, 1, 2)


@pytest.mark.parametrize("extra, where, words", [
    ("sweep:\n  scheme: spiral\n", "cases/x.yaml:52: sweep.scheme:",
     ["manual, automatic, multidimensional, grid", "'spiral'"]),
    ("sweep:\n  scheme: automatic\n  quantity: stage[1].flow_rate\n  values: [1]\n",
     "cases/x.yaml:53: sweep.quantity:", ["'stage[1].flow_rate'", "stage[1].isp", "target.theta"]),
    ("sweep:\n  scheme: automatic\n  quantity: costate.lambda_v.x\n  values: [1]\n",
     "cases/x.yaml:53: sweep.quantity:", ["level-1 variable"]),
    ("sweep:\n  scheme: multidimensional\n  to:\n    target.mass: 500 kg\n",
     "cases/x.yaml:54: sweep.to.target.mass:", ["target.r", "target.gamma"]),
    ("sweep:\n  scheme: multidimensional\n  to:\n    target.r: fast\n",
     "cases/x.yaml:54: sweep.to.target.r:", ["'fast'"]),
    ("sweep:\n  scheme: manual\n  quantity: stage[1].isp\n  values: [5100 s]\n  to: {target.r: 1}\n",
     "cases/x.yaml:55: sweep.to:", ["unknown key 'to'", "values, points"]),
    ("sweep:\n  scheme: grid\n  grid:\n    stage[1].isp: []\n", "cases/x.yaml:54: sweep.grid.stage[1].isp:",
     ["non-empty list"]),
    ("level2:\n  vary:\n    - stage[1].isp\n  tolerance: 0\n", "cases/x.yaml:54: level2.tolerance:",
     ["> 0 maximises, < 0 minimises"]),
    ("level2:\n  vary:\n    - stage[1].isp\n  objective: isp\n", "cases/x.yaml:54: level2.objective:",
     ["'isp'", "payload_ratio", "final_mass"]),
    ("level2:\n  vary:\n    - stage[1].isp\n  optimizer: {use: scipy-minimize, method: BFGS}\n",
     "cases/x.yaml:54: level2.optimizer.method:", ["Nelder-Mead, Powell, SLSQP", "'BFGS'"]),
    ("level2:\n  vary:\n    - stage[1].isp\nsweep:\n  scheme: automatic\n  quantity: target.r\n"
     "  values: [7.1e11]\n", "cases/x.yaml:55: sweep.scheme:", ["level 1 only", "manual or grid"]),
])
def test_messages(example1_start_text, extra, where, words):
    with pytest.raises(CaseError) as err:
        _load(example1_start_text, extra)
    text = str(err.value)
    assert text.startswith(where), text
    for w in words:
        assert w in text, text


def test_manual_points_carry_values_forward(example1_start_text):
    case = _load(example1_start_text, """sweep:
  scheme: manual
  points:
    - {target.theta: 138.5 deg}
    - {target.theta: 139 deg, target.r: 7.06e11 m}
""")
    sw = case.sweep
    assert sw.quantities == ("target.theta", "target.r") and sw.parameter == "target.theta"
    # the first point keeps the case's own target radius
    assert sw.values[0] == pytest.approx((math.radians(138.5), 7.0528e11))
    assert sw.values[1] == pytest.approx((math.radians(139.0), 7.06e11))
