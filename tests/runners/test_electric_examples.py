"""NBODY Examples 2 and 3 end to end, and a direct check that Example 3's transversality
conditions (eqs. (70a)-(70d)) found a stationary point of the payload.

Oracles: the printed solutions (TN D-7543 l. 1923-1938 and 2449-2501, OCR-corrected in
the inventory sec. 4.2-4.3) within the stated tolerances, and an independent
double-precision solution of the same problems (Example 2: 1199.77 kg at arrival, payload
0.05638, 13827 m/s; Example 3: Isp 3100.27 s, T/W 3.80475e-5, v_l 11443.10 m/s, v_r
43229.50 m/s, payload 0.049760).
"""

import math
from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

import pytest

from workbench.case import load_case
from workbench.report import electric_lines, stage_line
from workbench.runners import run

CASES = Path(__file__).resolve().parents[2] / "cases" / "nbody"


@pytest.fixture(scope="module")
def ex3_case():
    return load_case(CASES / "example3_jupiter_capture.yaml")


@pytest.fixture(scope="module")
def ex3(ex3_case):
    return run(ex3_case)


def test_example2_start_is_a_solution():
    """The printed start meets TOLER = 0.001 on run 1 (l. 1937): no iteration."""
    result = run(load_case(CASES / "example2_solar_probe.yaml"))
    assert result.status == "converged" and result.runs == 1
    h = result.headline()
    assert h["payload_ratio"] == pytest.approx(0.056444, abs=5e-4)  # 5.6443601e-2, l. 1938
    assert h["payload_ratio"] == pytest.approx(0.05638, abs=2e-5)  # double-precision solution
    assert h["delta_v"] == pytest.approx(13806.0, abs=40.0)  # DELV 13805.712, l. 1938
    assert h["delta_v"] == pytest.approx(13827.0, abs=2.0)
    assert h["final_mass"] == pytest.approx(1199.77, abs=0.05)  # printed 1200.7586 at EREF 1e-3
    assert result.solution["launch.speed"] == 13375.0  # as given (VB1)
    f = result.final_flight
    assert f.value("r") == pytest.approx(1.49597893e10, rel=1e-3)  # within TOLER x WEIGHT
    e = f.electric
    assert e.m0 == pytest.approx(2063.5164, abs=1e-3)
    assert e.m0_mref == pytest.approx(0.13313, abs=5e-6)  # M1/M0 = 0.133 (l. 1926)
    assert e.v_sd == pytest.approx(7596.8221, abs=2e-3)  # VSPH1
    assert e.budget.m_ps == pytest.approx(0.145, abs=5e-4)  # MPP/M1
    lines = electric_lines(f)
    assert lines[1].startswith("K1=.129  VJET1= 3811.0  VC1= 7810.0  VB1= 13375.000  VSPH1= 7596.822")
    assert stage_line(f, f.stages[-1]).endswith("PAYLOAD RATIO= 0.05638")


def test_example3_seven_variable_level1(ex3):
    """OPTC, OPTA, OPTVB1, OPTVB2 appended in NBODY's order with unit weights (l. 2311-2317);
    finite-difference partials; the optimum vehicle of l. 2451, 2497-2501."""
    assert ex3.status == "converged"
    setup = ex3.setup
    assert setup["vary"] == ["psi0", "psi_dot0", "kappa0", "stage[1].isp", "stage[1].thrust_to_weight",
                             "launch.speed", "capture.speed"]
    assert setup["match"] == ["r", "v", "gamma", "transversality.isp", "transversality.flow_rate",
                              "transversality.launch_speed", "transversality.retro_speed"]
    assert setup["weights"][3:] == [1.0, 1.0, 1.0, 1.0]
    assert setup["weights"][2] == pytest.approx(2 * math.pi)  # 360 deg for a zero path angle
    assert setup["partials"] == "finite-difference"
    x = ex3.solution
    h = ex3.headline()
    # the printed optimum and its tolerances
    assert h["payload_ratio"] == pytest.approx(0.04976, abs=5e-4)
    assert x["stage[1].isp"] == pytest.approx(3100.2576, abs=15.0)
    assert x["stage[1].thrust_to_weight"] == pytest.approx(3.805e-5, rel=1e-2)
    assert x["launch.speed"] == pytest.approx(11443.124, abs=10.0)
    assert x["capture.speed"] == pytest.approx(43229.507, abs=10.0)
    assert h["mass_ratio"] == pytest.approx(0.7435, abs=2e-3)
    # the independent double-precision solution
    assert x["stage[1].isp"] == pytest.approx(3100.27, abs=0.5)
    assert x["stage[1].thrust_to_weight"] == pytest.approx(3.80475e-5, rel=2e-5)
    assert x["launch.speed"] == pytest.approx(11443.10, abs=0.1)
    assert x["capture.speed"] == pytest.approx(43229.50, abs=0.05)
    assert h["payload_ratio"] == pytest.approx(0.049760, abs=2e-6)
    assert math.degrees(x["psi0"]) == pytest.approx(102.69922, abs=0.01)  # l. 2453 [corr]
    assert x["kappa0"] == pytest.approx(22.262549, abs=0.01)
    # coast from 690.87 d to arrival (l. 2467-2474)
    f = ex3.final_flight
    assert f.switches == 1
    t_coast = f.event_times("engine-switch")[0]
    assert t_coast / 86400 == pytest.approx(690.8666, abs=0.1)
    assert f.electric.capsule_ratio == pytest.approx(0.05213, abs=1e-5)  # CAPSML/M0, l. 2501
    assert f.electric.v_sa == pytest.approx(3699.0572, abs=0.5)  # VSPH2 (v_r to 0.01 m/s)


def test_example3_first_guess_error(ex3):
    """Run 1 is the printed first guess: tau = 0.4273 (l. 2321) from an accurate flight."""
    assert ex3.records[0].error == pytest.approx(0.4273, abs=1e-3)


@pytest.mark.parametrize("name, step", [
    ("stage[1].thrust_to_weight", 2e-3),
    ("stage[1].isp", 1e-2),
    ("launch.speed", 5e-4),
    ("capture.speed", 5e-4),
])
def test_example3_transversality_gives_a_stationary_payload(ex3_case, ex3, name, step):
    """Move one of the four vehicle parameters of the solution up and down, re-solve the
    trajectory part of level 1 (psi0, psi_dot0, kappa0 for r, v~, gamma~) and show that the
    payload does not improve: the transversality conditions found its maximum. (A step in
    v_r moves v_s,a 12 times as much (eq. (63)): its steps are the smallest.)"""
    l1 = ex3_case.level1
    trajectory_part = replace(l1, vary=l1.vary[:3], match=l1.match[:3], optimize=(), tolerance=1e-6)
    base = dict(ex3_case.inputs)
    base.update(ex3.solution)
    best = ex3.headline()["payload_ratio"]
    for sign in (1.0, -1.0):
        inputs = dict(base)
        inputs[name] = base[name] * (1.0 + sign * step)
        r = run(replace(ex3_case, inputs=MappingProxyType(inputs), level1=trajectory_part))
        assert r.status == "converged", r.message
        assert r.headline()["payload_ratio"] < best - 1e-7


def test_level2_does_not_move_the_transversality_solution(ex3_case, ex3):
    """Level 2 (scipy Nelder-Mead over T/W, Isp, v_l, v_r with the trajectory part of level 1
    re-solved to tau < 1e-7, the manual's alternative at l. 2503-2507) started at the level-1
    solution stays there: the payload is at its maximum within the optimizer's tolerance."""
    from workbench.case import loads_case

    text = (CASES / "example3_jupiter_capture.yaml").read_text()
    text = text.replace("  optimize: [flow_rate, isp, launch_speed, retro_speed]   # OPTA, OPTC, OPTVB1, OPTVB2\n", "")
    text = text.replace("  partials: finite-difference", "  partials: finite-difference\n  tolerance: 1.0e-7")
    text += """
level2:
  vary: ['stage[1].isp', 'stage[1].thrust_to_weight', launch.speed, capture.speed]
  tolerance: 1.0e-7
  maxnum: 5000
  optimizer: {use: scipy-minimize, method: Nelder-Mead, xtol: 1.0e-5, maxiter: 400}
"""
    case = loads_case(text, "example3_level2.yaml")
    inputs = dict(case.inputs)
    inputs.update(ex3.solution)
    result = run(replace(case, inputs=MappingProxyType(inputs)))
    assert result.status == "converged"
    x = result.solution
    assert x["stage[1].isp"] == pytest.approx(ex3.solution["stage[1].isp"], abs=0.5)
    assert x["stage[1].thrust_to_weight"] == pytest.approx(ex3.solution["stage[1].thrust_to_weight"], rel=2e-4)
    assert x["launch.speed"] == pytest.approx(ex3.solution["launch.speed"], abs=0.5)
    assert x["capture.speed"] == pytest.approx(ex3.solution["capture.speed"], abs=0.2)
    assert result.headline()["payload_ratio"] == pytest.approx(ex3.headline()["payload_ratio"], abs=1e-7)
