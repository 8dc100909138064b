"""Example 3's optimum by level 2 instead of transversality conditions (TN D-7543
l. 2503-2507): NBODY's univariate level-2 search over T/W, Isp, v_l and v_r, level 1 at
NOPT 3 on r, v~, gamma~.

Expected: the level-1 transversality solution (tests/runners/test_electric_examples.py;
an independent double-precision solution gives Isp 3100.27 s, T/W 3.80475e-5,
v_l 11443.10 m/s, v_r 43229.50 m/s, payload ratio 0.049760) within the issue's tolerances
(15 s, 1 %, 10 m/s, 10 m/s, 5e-4); printed l. 2451-2501: 3100.2576 s, 3.8048110e-5,
11443.124 m/s, 43229.507 m/s, 0.04976.
"""

from pathlib import Path

from workbench.case import load_case
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example3_jupiter_capture_level2.yaml"


def test_example3_by_level2():
    result = run(load_case(CASE))
    assert result.status == "converged", result.message
    z = result.solution
    assert abs(z["stage[1].isp"] - 3100.27) < 15.0  # s
    assert abs(z["stage[1].thrust_to_weight"] / 3.80475e-5 - 1.0) < 0.01
    assert abs(z["launch.speed"] - 11443.10) < 10.0  # m/s
    assert abs(z["capture.speed"] - 43229.50) < 10.0  # m/s
    assert abs(result.headline()["payload_ratio"] - 0.049760) < 5e-4
