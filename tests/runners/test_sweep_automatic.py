"""Automatic sweeps (TN D-7543, l. 1200-1208) on any named input quantity: the program
picks the steps, backs off when the starting error exceeds 0.3, prints at SVALUE."""

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.runners import SweepNote, run


def _case(start_text, sweep):
    return loads_case(start_text.split("\noutput:")[0] + "\n" + sweep, "auto.yaml")


def _direct(start_text, isp):
    """Level 1 alone at another Isp, from the start case's guess."""
    text = start_text.replace("isp: 5000 s", f"isp: {isp} s")
    return run(loads_case(text, "direct.yaml"))


@pytest.mark.parametrize("fit", ["", "  fit_order: 2\n  fit_points: 3\n"])
def test_isp_sweep_reaches_each_svalue(example1_start_text, fit):
    case = _case(example1_start_text, """
sweep:
  scheme: automatic
  quantity: stage[1].isp      # IAA = 418 (Example 2 sweeps it so, l. 1860)
  values: [5500 s, 6500 s]    # SVALUE: full printouts there; the sweep ends at the last
""" + fit)
    result = run(case)
    assert result.status == "converged", result.message
    isp = [p.parameters["stage[1].isp"] for p in result.points]
    assert isp[0] == 5000.0 and isp[-1] == 6500.0 and 5500.0 in isp
    assert all(b > a for a, b in zip(isp, isp[1:]))
    assert [p.printed for p in result.points] == [v in (5500.0, 6500.0) for v in isp]
    # first step s2 = 1.01 s1 (l. 1198), then growing
    assert isp[1] == pytest.approx(5050.0)
    steps = np.diff(isp)
    assert steps[1] > steps[0]
    # starting errors stay below the cut-back limit and near or under ERRBAR = 0.1
    assert all(p.start_error <= 0.3 for p in result.points[1:])
    # the same solution as level 1 alone at the last value, to the level-1 tolerance
    # (TOLER = 1e-4 in tau, eq. (93), allows relative differences of that order)
    direct = _direct(example1_start_text, 6500)
    assert direct.converged
    assert result.headline()["payload_ratio"] == pytest.approx(direct.headline()["payload_ratio"], rel=1e-4)


def test_oversized_steps_are_cut_back(example1_start_text):
    # a first step of the whole range (first_step 1) starts far off: the program shortens the
    # step and retries (l. 1202), and still reaches the value
    case = _case(example1_start_text, """
sweep:
  scheme: automatic
  quantity: target.theta
  values: [60 deg]
  first_step: 1.0
""")
    events = []
    result = run(case, observer=events.append)
    notes = [e.text for e in events if isinstance(e, SweepNote)]
    assert any("starting error" in n and "cut back" in n for n in notes)
    assert result.status == "converged", result.message
    assert result.achieved["theta"] == pytest.approx(np.radians(60.0), rel=1e-4)
    # every kept point started within the limit; the rejected starts are runs too
    assert all(p.start_error <= 0.3 for p in result.points)
    assert result.runs > sum(p.runs for p in result.points) - 1
