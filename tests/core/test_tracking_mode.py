"""The ``tracking`` mode plugin on cases/maestro/rae_b_tracking.yaml: the section's
validation, the visibility windows of the engine's flight against ERFA's alt-az on the same
interpolated trajectory, the history's range rate against differences of the range, the
Doppler shifts, VIEW's percent and SUNMIN against brute force."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from workbench import tracking as T
from workbench.case import loads_case
from workbench.errors import CaseError
from workbench.runners import run

from test_tracking import erfa_look  # tests/core is on the path (pytest prepend mode)

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "rae_b_tracking.yaml"
TEXT = CASE.read_text()


def _case(text=TEXT):
    return loads_case(text, "rae_b_tracking.yaml")


@pytest.fixture(scope="module")
def flown():
    """(case, model, flight, block) of the case."""
    from wb_builtin.maestro.tracking import _carriers, analyse

    from workbench.engine.flight import FlightModel

    case = _case()
    model = FlightModel(case)
    flight = model.fly(dict(case.inputs))
    spec = dict(case.sections["tracking"])
    spec["carriers"] = _carriers(spec["carriers"])
    return case, model, flight, analyse(case, model, flight, spec)


def test_the_section_chooses_the_mode_and_is_validated():
    case = _case()
    assert case.mode == "tracking"
    at = TEXT.splitlines().index("tracking:") + 1
    bad = TEXT.replace("  stations: [manual]", "  stations: [manual, {name: x, latitude: 95, longitude: 0}]")
    with pytest.raises(CaseError) as exc:
        _case(bad)
    assert str(exc.value).startswith(f"rae_b_tracking.yaml:{at + 1}: tracking.stations: item 2 (x): latitude: "
                                     "expected -90 to 90 deg, got 95")
    with pytest.raises(CaseError) as exc:
        _case(TEXT.replace("  occulting: [moon]", "  occulting: [pluto]"))
    assert str(exc.value).startswith(f"rae_b_tracking.yaml:{at + 3}: tracking.occulting: expected a list of bodies "
                                     "from moon")
    with pytest.raises(CaseError) as exc:
        _case(TEXT.replace("  reorientation_time: 0 s\n", ""))
    assert "SUNMIN needs reorientation_time, spin_axis_from and spin_axis_to together" in str(exc.value)
    user = _case(TEXT.replace("  stations: [manual]", "  stations: [{name: goldstone, latitude: 35.2 deg, "
                                                       "longitude: -116.8, radius: 6372 km}]"))
    from wb_builtin.maestro.tracking import parse_stations

    (st,) = parse_stations(user.sections["tracking"]["stations"])
    assert (st.name, math.degrees(st.latitude), math.degrees(st.longitude), st.radius) == pytest.approx(
        ("goldstone", 35.2, -116.8, 6.372e6))


def test_run_writes_the_block():
    res = run(_case())
    assert res.status == "completed", res.message
    b = res.block
    assert set(b["stations"]) == {s.name for s in T.MANUAL_STATIONS}
    assert sum(len(s["windows"]) for s in b["stations"].values()) >= 20
    assert b["record_spacing_max"] <= 60.0 + 1e-6


def test_windows_of_the_flight_agree_with_erfa_within_one_second(flown):
    """Every rise and set of the engine's flight (the same Hermite-interpolated positions)
    against ERFA's elevations: within 1 s (measured 0.054 s over 41 edges)."""
    from wb_builtin.maestro.tracking import Track

    case, model, flight, block = flown
    epoch = float(case.inputs["epoch"])
    track = Track(model, flight, epoch)
    times = epoch + np.arange(0.0, track.t[-1], 120.0)
    worst, n = 0.0, 0
    for st in T.MANUAL_STATIONS:
        el = np.array([erfa_look(t, track.position(t), st)[0] for t in times])
        ref = [brentq(lambda t: erfa_look(t, track.position(t), st)[0], times[k - 1], times[k], xtol=1e-4) - epoch
               for k in range(1, len(times)) if (el[k - 1] > 0) != (el[k] > 0)]
        mine = [w[key] for w in block["stations"][st.name]["windows"] for key, cause in
                (("rise", "rise_cause"), ("set", "set_cause")) if w[cause] == "horizon"]
        assert len(mine) == len(ref)
        if ref:
            worst = max(worst, float(np.max(np.abs(np.subtract(mine, ref)))))
        n += len(ref)
    assert n >= 30 and worst < 1.0


def test_history_range_rate_and_doppler(flown):
    """The history's range rate (the record's own velocity) against a centred difference
    (h = 10 s) of the range along the interpolated flight: within 1e-3 m/s (measured 8.6e-5); the shifts are
    -f RDOT / c."""
    from wb_builtin.maestro.tracking import Track

    case, model, flight, block = flown
    epoch = float(case.inputs["epoch"])
    track = Track(model, flight, epoch)
    h = block["history"]
    worst = 0.0
    for st in T.MANUAL_STATIONS[:3]:
        row = h["stations"][st.name]
        for k, t in enumerate(h["t"][1:-1], start=1):
            def rng(tt, st=st):
                return np.linalg.norm(T.to_earth_fixed(epoch + tt) @ track.position(epoch + tt)
                                      - T.station_position(st))
            fd = (-rng(t + 20) + 8 * rng(t + 10) - 8 * rng(t - 10) + rng(t - 20)) / 120.0
            worst = max(worst, abs(fd - row["range_rate"][k]))
            for f, shift in zip(block["carriers"], row["doppler"][k]):
                assert shift == pytest.approx(-f * row["range_rate"][k] / T.C_LIGHT, rel=1e-12, abs=1e-12)
    assert worst < 1e-3


def test_view_and_sunmin_in_the_block(flown):
    """The lit percents lie in [0, 100]; SUNMIN equals the least angle over 200 001 points of
    the block's arc (the spacing's error at 77 deg is below 1e-9 rad)."""
    case, model, flight, block = flown
    lit = block["history"]["lit_percent"]
    assert all(0.0 <= p <= 100.0 for p in lit["earth"] + lit["moon"])
    re = block["reorientation"]
    a, b, s = (np.asarray(re[k]) for k in ("from", "to", "sun_direction"))
    ah, bh = a / np.linalg.norm(a), b / np.linalg.norm(b)
    perp = bh - (bh @ ah) * ah
    perp /= np.linalg.norm(perp)
    lam = np.linspace(0.0, math.acos(ah @ bh), 200001)
    arc = np.cos(lam)[:, None] * ah + np.sin(lam)[:, None] * perp
    brute = float(np.min(np.arctan2(np.linalg.norm(np.cross(arc, s), axis=-1), arc @ s)))
    assert re["sun_angle_min"] == pytest.approx(brute, abs=1e-6)


def test_lunar_orbit_occultations_on_the_engine_flight():
    """cases/maestro/rae_b_lunar_orbit_tracking.yaml, the Moon the central body: every edge
    the block gives to the Moon is where the ray from the spacecraft to the station starts
    or stops meeting the Moon's sphere (1738.09 km, DE421 Moon) 1 s either side, on the
    engine's flight."""
    from wb_builtin.maestro.tracking import Track, _carriers, analyse

    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry

    case = loads_case((CASE.parent / "rae_b_lunar_orbit_tracking.yaml").read_text(), "rae_b_lunar_orbit_tracking.yaml")
    model = FlightModel(case)
    flight = model.fly(dict(case.inputs))
    spec = dict(case.sections["tracking"], carriers=_carriers(case.sections["tracking"]["carriers"]))
    block = analyse(case, model, flight, spec)
    epoch = float(case.inputs["epoch"])
    track = Track(model, flight, epoch)
    eph = default_registry().get("ephemerides", "jpl-de")(frame="icrf")

    def hidden(t, st):
        moon = T.earth_centred(eph, "moon", epoch + t)[:3]
        m = T.to_earth_fixed(epoch + t)
        r = m @ track.position(epoch + t)
        R = r - m @ moon
        d = T.station_position(st) - r
        d /= np.linalg.norm(d)
        b = -(R @ d)
        return b > 0.0 and b * b - (R @ R - T.R_MOON ** 2) >= 0.0

    edges = 0
    for st in T.MANUAL_STATIONS:
        for w in block["stations"][st.name]["windows"]:
            for t, cause, inward in ((w["rise"], w["rise_cause"], 1.0), (w["set"], w["set_cause"], -1.0)):
                if cause == "moon":
                    edges += 1
                    assert not hidden(t + inward, st) and hidden(t - inward, st)
        for o in block["stations"][st.name]["occultations"]["moon"]:
            assert hidden(0.5 * (o["start"] + o["end"]), st)
    assert edges >= 40
