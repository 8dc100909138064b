"""NBODY Example 4 end to end: the nuclear shuttle's level-1 problem (TN D-7543 l. 2509-2889).

With the manual's level-2 optimum fixed (ELEV = 89.3642712 deg, (t_f)_1 = 222.64879 s), level 1
on (psi0, psi_dot0, (t_f)_2) to burnout altitude 444 165 m, speed 7643.8 m/s and path angle 0.
Printed (inventory 4.4): psi0 = 61.721548 deg, (t_f)_2 = 964.13822 s, DELV 6002 + 3946 = 9948 m/s,
mass ratio 0.16940, payload ratio 0.03334 (l. 2773, 2888). The tolerances on the printed
values cover NBODY's single-precision integration at EREF 1e-4 (its trajectory is lofted
differently by about 0.3 deg at 200 s); the tight ones are an independent double-precision
solution of the same case (psi0 60.8 deg, (t_f)_2 963.9 s, total DELV 9947.2 m/s, mass ratio
0.16942, payload ratio 0.03336).
"""

import json
import math

import pytest

from workbench import report
from workbench.case import load_case
from workbench.runners import run


@pytest.fixture(scope="module")
def example4(request):
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example4_nuclear_shuttle.yaml"
    case = load_case(path)
    return case, run(case)


def test_level1_converges_to_the_injection_conditions(example4):
    case, res = example4
    assert res.status == "converged"
    # NOPT 7 with atmospheric terms: NBODY used finite differences; every term now supplies
    # its Jacobian, so level 1 carries the sensitivity columns (stage 2 only: the unknowns
    # enter at its start)
    assert res.setup["partials"] == "integrated"
    assert res.trajectories == res.runs  # no perturbation flights
    assert res.runs <= 8
    a = res.achieved
    assert a["altitude"] == pytest.approx(444165.0, abs=50.0)
    assert a["v"] == pytest.approx(7643.8, abs=1.0)
    assert math.degrees(a["gamma"]) == pytest.approx(0.0, abs=0.05)


def test_solution_against_the_printed_one(example4):
    _, res = example4
    f = res.final_flight
    s1, s2 = f.stages
    assert math.degrees(res.solution["psi0"]) == pytest.approx(61.0, abs=1.5)  # printed 61.721548
    assert res.solution["stage[2].duration"] == pytest.approx(964.0, abs=2.0)  # printed 964.13822
    assert s1.delta_v == pytest.approx(6002.0, abs=15.0)  # "PHASE 1 COMPLETED. DELV= 6002."
    assert s1.mass_ratio == pytest.approx(0.23689, abs=1e-5)
    assert f.delta_v == pytest.approx(9948.0, abs=20.0)  # "TOTAL DELV= 9948."
    assert f.payload_ratio == pytest.approx(0.03334, abs=5e-4)  # "PAYLOAD RATIO= 0.03334"
    assert f.final_mass / f.initial_mass == pytest.approx(0.16940, abs=3e-4)
    # the path angle passes through zero once before burnout (LOOKX = -479), at 733.1 s printed
    assert len(f.events) == 1 and f.events[0][1] == "gamma"
    assert f.events[0][0] == pytest.approx(733.1, abs=8.0)


def test_solution_against_an_independent_double_precision_check(example4):
    _, res = example4
    f = res.final_flight
    assert math.degrees(res.solution["psi0"]) == pytest.approx(60.8, abs=0.2)
    assert res.solution["stage[2].duration"] == pytest.approx(963.9, abs=0.3)
    assert f.stages[0].delta_v == pytest.approx(6002.3, abs=0.1)
    assert f.delta_v == pytest.approx(9947.2, abs=1.0)
    assert f.final_mass / f.initial_mass == pytest.approx(0.16942, abs=3e-5)
    assert f.payload_ratio == pytest.approx(0.03336, abs=3e-5)


def test_full_output_has_the_launch_vehicle_lines(example4):
    case, res = example4
    lines = report.full_output(res.final_flight, case.output_steps, "earth")
    text = "\n".join(lines)
    assert lines[0].startswith("STEP= 0. + 0.  LAT.= 0  LONG.= 0  AZI.= 90.000000  ELEV.= 89.364271  ALT.= 10.000000")
    assert lines[1].startswith("TIME= 0  VEL.= 0  RMASS= 2000000.0  X= 6378170.0  Y= 0  Z= 0")
    assert ("2 DIMENSIONS  7 DIFF.EQNS.  T/W= 1.2500000  ISP= 425.00000  PFLOW= 6854.8023  REFA= 100.00000  "
            "AEXIT= 40.000000") in lines
    assert "PHASE 1 COMPLETED.  DELV= 6002.  MASS RATIO= 0.23689" in lines
    assert any(line.startswith("2 DIMENSIONS  14 DIFF.EQNS.  T/W= 0.3545900") for line in lines)
    last = [line for line in lines if line.startswith("PHASE 2 COMPLETED.")]
    assert len(last) == 1 and "TOTAL DELV= 9947." in last[0] and "PAYLOAD RATIO= 0.0333" in last[0]
    for key in ("BETA= 0  R PATH ANGLE=", "DRAG=", "VR=", "G=", "PUSH=", "ALT.=", "MACH NUMBER=", "LIFT=",
                "CD=", "Q=", "HEAT="):
        assert key in text
    assert text.count("TRAJECTORY INTERRUPT -- gamma = ") == 1
    # the first block after the rise: VR = 58.06 m/s, PUSH = 13.301148 (printed, l. 2742)
    first = next(line for line in lines if line.startswith("BETA="))
    assert "VR= 58.0597" in first and "PUSH= 13.30117" in first


def test_results_contract(example4, tmp_path):
    _, res = example4
    path = tmp_path / "ex4.json"
    res.write_json(path)
    data = json.loads(path.read_text())
    assert data["status"] == "converged"
    assert data["payload_ratio"] == pytest.approx(0.03336, abs=3e-5)
    assert [s["index"] for s in data["stages"]] == [1, 2]
    assert data["stages"][0]["t_start"] == 0.0
    assert data["solution"]["psi0"]["unit"] == "deg"


def test_level2_from_the_manuals_first_guesses():
    """The whole example: level 2 on the elevation and (t_f)_1 from 89.4 deg and 220 s
    (PERT2 = 0.0003) ends near the printed 89.3642712 deg, 222.64879 s, payload 0.03334."""
    from pathlib import Path

    case = load_case(Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example4_nuclear_shuttle_level2.yaml")
    res = run(case)
    assert res.status == "converged"
    assert math.degrees(res.solution["earth_fixed.elevation"]) == pytest.approx(89.364, abs=0.02)
    assert res.solution["stage[1].duration"] == pytest.approx(222.65, abs=1.0)
    assert res.final_flight.payload_ratio == pytest.approx(0.03334, abs=1e-4)


def _solved(text, adjoints):
    from dataclasses import replace

    from workbench.case import loads_case

    case = loads_case(text, "example4.yaml")
    case = replace(case, adjoints=adjoints, level1=replace(case.level1, tolerance=1e-10))
    result = run(case)
    assert result.status == "converged"
    return result


def test_reduced_and_full_adjoints():
    """NBODY ignored the Earth and air terms in its costate equations (l. 462); the case asks
    for that (``adjoints: nbody``). The manual's Example 4 flies its optimal stage in vacuum
    around a spherical Earth, so the full adjoints are the same equations there: the two
    solutions are identical. With the oblate Earth (J2-J4) they differ: the full adjoints
    steer differently (psi0 by 0.008 deg) and the payload gains 1.1e-10 (0.19 g of 339 t, the
    true extremal being the better one), both solved to tau < 1e-10."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example4_nuclear_shuttle.yaml").read_text()
    assert "adjoints: nbody" in text
    nbody, full = _solved(text, "nbody"), _solved(text, "full")
    assert full.headline()["payload_ratio"] == nbody.headline()["payload_ratio"]
    assert full.solution == nbody.solution
    oblate = text.replace("    - use: earth-rotation    # 7.29211515e-5 rad/s (Table I)\n",
                          "    - use: earth-rotation    # 7.29211515e-5 rad/s (Table I)\n    - use: oblate-earth\n")
    nbody, full = _solved(oblate, "nbody"), _solved(oblate, "full")
    d_psi = math.degrees(full.solution["psi0"] - nbody.solution["psi0"])
    d_pay = full.headline()["payload_ratio"] - nbody.headline()["payload_ratio"]
    assert 1e-3 < abs(d_psi) < 0.1  # deg: the J2 terms in the costates move the initial steering
    assert 0.0 < d_pay < 1e-8  # the full adjoints' extremal carries (slightly) more payload
