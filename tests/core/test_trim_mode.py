"""MAESTRO mode 7 as the ``trim`` mode plugin, through the case path (cases/maestro/rae_b_trim.yaml):
the section's validation, the manual's rule of thumb (22.94 m/s per degree at 2838 km, l. 8553),
the coplanar limit against the vis-viva Hohmann transfer, the dead band, and the JSON block."""

import json
import math
from pathlib import Path

import pytest

from workbench import cli
from workbench.case import loads_case
from workbench.errors import CaseError
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "rae_b_trim.yaml"
TEXT = CASE.read_text()
MU = 4902780915138.736  # m^3/s^2: the point-mass Moon of the case (the workbench's lunar GM)
R_D = 2.838e6  # m


def _case(text=TEXT):
    return loads_case(text, "rae_b_trim.yaml")


def _circular(inc_deg, r=R_D):
    """The case text with a circular initial orbit of radius r at inclination inc_deg."""
    v = math.sqrt(MU / r)
    i = math.radians(inc_deg)
    old = TEXT[TEXT.index("initial_state:"):TEXT.index("trim:")]
    new = (f"initial_state:\n  position: [{r!r} m, 0 m, 0 m]\n"
           f"  velocity: [0 m/s, {v * math.cos(i)!r} m/s, {v * math.sin(i)!r} m/s]\n\n")
    return TEXT.replace(old, new)


def test_the_section_chooses_the_mode_and_is_validated():
    case = _case()
    assert case.mode == "trim"
    assert case.sections["trim"]["radius"] == R_D and case.inputs["trim.inclination"] == pytest.approx(
        math.radians(59.0), abs=1e-15)
    at = TEXT.splitlines().index("trim:") + 1
    with pytest.raises(CaseError) as exc:
        _case(TEXT.replace("  radius: 2838 km", "  radius: -2838 km"))
    assert str(exc.value).startswith(f"rae_b_trim.yaml:{at + 1}: trim.radius: expected a value > 0")
    with pytest.raises(CaseError) as exc:
        _case(TEXT.replace("  dead_band: 0 deg", "  deadband: 0 deg"))
    assert str(exc.value).startswith(f"rae_b_trim.yaml:{at + 3}: trim.deadband: unknown key 'deadband' (allowed: "
                                     "radius, inclination, dead_band")
    with pytest.raises(CaseError) as exc:
        _case(TEXT.replace("  inclination: 59 deg      # i_d\n", ""))
    assert str(exc.value) == f"rae_b_trim.yaml:{at + 1}: trim.inclination: missing required value (deg)"


@pytest.mark.parametrize("degrees", [1.0, 2.0])
def test_rule_of_thumb_22_94_m_s_per_degree_through_the_case(degrees):
    """l. 8553: a plane change on the 2838 km circle costs about sqrt(mu / r_d) = 22.94 m/s per
    degree; both strategies of the mode give 2 v sin(di / 2) for a circular orbit (22.9396
    m/s for 1 deg, 45.8736 m/s for 2: the small-angle rule within 0.01 m/s per degree)."""
    res = run(_case(_circular(59.0 - degrees)))
    assert res.status == "completed", res.message
    block = res.block
    exact = 2.0 * math.sqrt(MU / R_D) * math.sin(math.radians(degrees) / 2.0)
    for strategy in ("two_impulse", "hohmann"):
        assert abs(block[strategy]["total"] - exact) < 1e-3  # m/s
        assert abs(block[strategy]["total"] / degrees - 22.94) < 0.01  # m/s per degree
    assert abs(block["hohmann"]["dv1"]) < 1e-6 and abs(block["hohmann"]["dv2"]) < 1e-6


def test_coplanar_limit_is_the_vis_viva_hohmann_transfer():
    """The case's 2700 x 3300 km ellipse to the 2838 km circle in its own plane: from apoapsis
    down to r_d, by vis-viva; the two-impulse optimum is that transfer (within 1 mm/s)."""
    res = run(_case(TEXT.replace("inclination: 59 deg", "inclination: 58 deg")))
    r_p, r_a = 2.7e6, 3.3e6

    def speed(r, a):  # vis-viva
        return math.sqrt(MU * (2.0 / r - 1.0 / a))
    dv1 = speed(r_a, 0.5 * (R_D + r_a)) - speed(r_a, 0.5 * (r_p + r_a))  # raise the periapsis to r_d
    dv2 = speed(R_D, 0.5 * (R_D + r_a)) - math.sqrt(MU / R_D)
    b = res.block
    assert abs(b["hohmann"]["total"] - (dv1 + dv2)) < 1e-3  # m/s; 15.78 + 48.57 m/s
    assert abs(b["two_impulse"]["total"] - (dv1 + dv2)) < 1e-3
    assert abs(abs(b["two_impulse"]["true_anomaly"]) - math.pi) < 1e-4  # rad: at apoapsis
    assert b["hohmann"]["dv_plane"] < 1e-4  # m/s: the state's 0.1 mm/s rounding leaves 1e-8 rad


def test_the_case_shares_the_plane_change_and_the_dead_band_removes_it(tmp_path):
    """One degree of plane change with the radius change: Sun's optimum costs less than the
    Hohmann transfer plus its plane change (measured 68.163 against 84.529 m/s); within a
    two-degree dead band no plane change is made and both are the coplanar transfer."""
    out = tmp_path / "trim.json"
    assert cli.main(["run", str(CASE), "--json", str(out), "--quiet"]) == 0
    block = json.loads(out.read_text())["trim"]
    assert block["best"] == "two_impulse" and block["saving"] > 10.0  # m/s
    two, hoh = block["two_impulse"], block["hohmann"]
    assert abs(two["dv1"] + two["dv2"] - two["total"]) < 1e-9
    assert abs(hoh["dv_plane"] - 2.0 * math.sqrt(MU * 2.97e6) / 3.3e6 * math.sin(math.radians(0.5))) < 1e-3
    # the fuel by the rocket equation at ASPMC = 226 s from 260.3 kg
    assert abs(two["fuel"] - 260.3 * -math.expm1(-two["total"] / (9.80665 * 226.0))) < 1e-9
    band = run(_case(TEXT.replace("dead_band: 0 deg", "dead_band: 2 deg"))).block
    assert band["desired"]["plane_change"] == 0.0 and band["hohmann"]["dv_plane"] == 0.0
    assert abs(band["two_impulse"]["total"] - band["hohmann"]["total"]) < 1e-3


def test_an_initial_orbit_that_is_not_an_ellipse_fails_with_a_message():
    res = run(_case(TEXT.replace("748.9372 m/s", "1748.9372 m/s")))  # a hyperbola
    assert res.status == "failed" and "not an ellipse" in res.message
