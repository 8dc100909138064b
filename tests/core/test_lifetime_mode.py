"""MAESTRO mode 6 as the ``lifetime`` mode plugin (cases/maestro/lunar_lifetime.yaml: a 30 x
8000 km lunar orbit at 80 degrees under the L1 field, the Earth and the Sun, which the
Earth's pull brings down in about nine days).

References: the engine's Cowell flight with DOP853 at rtol 1e-11 (its located altitude
event is the impact), against which the averaged mean elements of workbench.propagation
(METH 5 with AVSTRT) are checked; the J2-only averaged rates against the analytic secular
rates are tests/engine/test_maestro_methods.py::test_averaged_j2_secular_rates (node 1.5e-7,
perigee 2.4e-7 relative), the same averaging this mode runs.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.errors import CaseError
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "lunar_lifetime.yaml"
TEXT = CASE.read_text()
MU = 4902780915138.736  # m^3/s^2, the workbench's lunar GM


def _case(text=TEXT):
    return loads_case(text, "lunar_lifetime.yaml")


@pytest.fixture(scope="module")
def flown():
    case = _case()
    assert case.mode == "lifetime"
    res = run(case)
    assert res.status == "completed", res.message
    return case, res


def test_averaged_lifetime_agrees_with_cowell(flown):
    """Both methods find the impact at the same periapsis passage: the averaged lifetime is
    within 1 % of Cowell's (measured 9.0573 d against 9.0569 d, +4.8e-5, 38 s) and within a
    quarter of the final orbit's period (10 800 s); Cowell ends on the surface (its altitude
    event, 1 m)."""
    case, res = flown
    b = res.block
    avg, cow = b["averaged"], b["cowell"]
    assert avg["impact"] and cow["impact"]
    assert abs(b["difference"]) < 0.01
    assert abs(avg["lifetime"] - cow["lifetime"]) < 0.25 * 43200.0
    assert 8.5 * 86400 < cow["lifetime"] < 10 * 86400
    f = res.final_flight
    assert f.final_t == pytest.approx(cow["lifetime"], abs=1e-6)
    assert f.value("altitude") == pytest.approx(0.0, abs=1.0)
    # the averaged run stops at the first periapsis passage once the mean periapsis is down
    h = avg["history"]
    assert h["periapsis_altitude"][-1] <= 0.0 < h["periapsis_altitude"][0]
    assert avg["steps"] < 100 < cow["steps"]


def test_histories_of_periapsis_eccentricity_inclination(flown):
    """The histories start at the case's orbit: Cowell's osculating periapsis altitude 30 km
    (1 m), e 0.692754 (1e-9), i 80 deg (1e-9 rad); the averaged mean elements lie within
    3 km, 1e-3 and 0.05 deg of the osculating ones over the run (measured 1.7 km, 2.0e-4
    and 0.034 deg: the short-period terms the averaging leaves out)."""
    case, res = flown
    cow = res.block["cowell"]["history"]
    avg = res.block["averaged"]["history"]
    assert cow["periapsis_altitude"][0] == pytest.approx(30e3, abs=1.0)
    assert cow["eccentricity"][0] == pytest.approx(0.692754328628051, abs=1e-9)
    assert cow["inclination"][0] == pytest.approx(math.radians(80.0), abs=1e-9)
    t_c = np.asarray(cow["t"])
    for key, tol in (("periapsis_altitude", 3e3), ("eccentricity", 1e-3), ("inclination", math.radians(0.05))):
        a = np.asarray(avg[key])
        c = np.interp(avg["t"], t_c, cow[key])
        assert np.max(np.abs(a - c)) < tol, key


def test_no_impact_before_the_end_and_one_method():
    """Five days: neither method reaches the surface; both end at 5 d (the averaged run at
    its last step, within 1 s), and Cowell alone runs with method: cowell."""
    text = TEXT.replace("duration: 60 d", "duration: 5 d")
    res = run(_case(text))
    assert res.status == "completed", res.message
    b = res.block
    assert not b["averaged"]["impact"] and not b["cowell"]["impact"]
    assert b["cowell"]["end"] == pytest.approx(5 * 86400, abs=1e-6)
    assert b["averaged"]["end"] == pytest.approx(5 * 86400, abs=1.0)
    assert "no impact" in res.message and "difference" not in b
    res = run(_case(text.replace("method: both", "method: cowell")))
    assert "averaged" not in res.block and "cowell" in res.block


def test_json_block_and_figures(flown, tmp_path):
    """The block is in the results JSON under ``lifetime``; the three figures (periapsis
    altitude, e, i) are in its ``plots`` and ``workbench plot`` draws them as PNG."""
    from workbench.plotcmd import write_json_plots
    from workbench.outfiles import finite_json

    case, res = flown
    data = json.loads(json.dumps(finite_json(res.to_json())[0]))
    assert data["mode"] == "lifetime" and data["lifetime"]["cowell"]["impact"]
    names = [f["name"] for f in data["plots"]["figures"]]
    assert names == ["lifetime-periapsis", "lifetime-eccentricity", "lifetime-inclination"]
    path = tmp_path / "lt.json"
    path.write_text(json.dumps(data))
    pytest.importorskip("matplotlib")
    written = [p.name for p in write_json_plots(path, tmp_path)]
    assert "lt-lifetime-periapsis.png" in written
    assert (tmp_path / "lt-lifetime-periapsis.png").stat().st_size > 1000


def test_bad_method_is_located():
    at = TEXT.splitlines().index("lifetime:") + 1
    with pytest.raises(CaseError) as exc:
        _case(TEXT.replace("  method: both", "  method: encke"))
    msg = str(exc.value)
    assert msg.startswith(f"lunar_lifetime.yaml:{at + 2}: lifetime.method:") and "averaged" in msg


def test_an_orbit_starting_below_the_impact_altitude_fails_clearly():
    res = run(_case(TEXT.replace("  impact_altitude: 0 km", "  impact_altitude: 40 km")))
    assert res.status == "failed"
    assert res.message == "lifetime: the orbit starts at 30 km, not above the impact altitude (40 km)"
