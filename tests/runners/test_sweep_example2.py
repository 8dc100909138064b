"""Example 2's automatic sweep on the specific impulse, 2600 to 4000 s (inventory sec. 4.2).

Printed (TN D-7543 l. 2033, 2093, 2157 and the SVALUE printouts): payload ratio 0.056845,
0.055619, 0.052822 and launch speed 13536, 13714, 13879 m/s at 3000, 3500, 4000 s. The
manual converged these only to TOLER = 1e-3 at EREF = 1e-3; an independent accurate
solution gives 0.056847 / 13536.0, 0.055459 / 13716.9, 0.052981 / 13876.2, so the
tolerances (5e-4 in payload ratio, 15 m/s in launch speed) hold both.
"""

from pathlib import Path


from workbench.case import load_case
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example2_solar_probe_isp_sweep.yaml"
PRINTED = {3000.0: (0.056845, 13536.0), 3500.0: (0.055619, 13714.0), 4000.0: (0.052822, 13879.0)}


def test_example2_isp_sweep():
    result = run(load_case(CASE))
    assert result.status == "converged"
    at = {round(p.parameters["stage[1].isp"], 3): p for p in result.points if p.converged}
    for isp, (pay, vl) in PRINTED.items():
        point = at[isp]
        assert abs(point.flight.payload_ratio - pay) < 5e-4
        assert abs(point.solution["launch.speed"] - vl) < 15.0  # m/s
    # the first point is the 2600-s start: payload 0.056444 printed (l. 1938)
    assert abs(result.points[0].flight.payload_ratio - 0.0564436) < 5e-4
