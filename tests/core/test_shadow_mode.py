"""Shadow times (MAESTRO SHADOW, SADOUT, SHORB2, QUIKIE): the ``shadow-events`` force's located
crossings, the ``shadow`` mode (cases/maestro/lunar_shadow.yaml) and QUIKIE.

References:
* the line-of-sight model of workbench.shadow.sunlit_fraction (the overlap of the Sun's and
  the body's apparent disks, Montenbruck and Gill 2000, sect. 3.4.2: 0 in the umbra, below 1
  in the penumbra; the Earth's disk hidden by the Moon's for an occultation), sampled every
  second along the engine's own records and bisected between the samples, against the
  events the engine located with the cone distance;
* SHORB2's quartic (workbench.shadow.orbit_shadow, itself checked against brute force along
  the conic in tests/core/test_shadow.py) on circular orbits, against QUIKIE;
* the located passages, against which the per-orbit arcs on the osculating conic are checked.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from workbench import epochs, shadow as S
from workbench.case import loads_case
from workbench.constants import BODIES
from workbench.runners import run

CASE = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "lunar_shadow.yaml"
TEXT = CASE.read_text()
R_MOON, R_EARTH = BODIES["moon"][2], BODIES["earth"][2]


def _case(text=TEXT):
    return loads_case(text, "lunar_shadow.yaml")


@pytest.fixture(scope="module")
def mode_result():
    res = run(_case())
    assert res.status == "completed", res.message
    return res


def _inside(model, epoch, kind, body, t, r):
    """The line-of-sight model at r (Moon-centred) and t: inside the cone of ``kind`` behind ``body``."""
    sun = model.body_state("sun", "moon", epoch + t)[:3]
    if kind == "occultation":  # the Earth's disk hidden behind the Moon's
        return S.sunlit_fraction(r, model.body_state("earth", "moon", epoch + t)[:3], R_MOON, R_EARTH) == 0.0
    if body == "earth":
        b = model.body_state("earth", "moon", epoch + t)[:3]
        r, sun, radius = r - b, sun - b, R_EARTH
    else:
        radius = R_MOON
    f = S.sunlit_fraction(r, sun, radius)
    return f == 0.0 if kind == "umbra" else f < 1.0


def _sampled_crossings(model, flight, epoch, kind, body):
    """The model's crossings between the 1 s records, bisected to 1e-4 s along the conic
    of the record before (its perturbations move the vehicle by micrometres in a second)."""
    from workbench.astro import kepler

    mu = 4902780915138.736
    inside = np.array([_inside(model, epoch, kind, body, float(t), y[:3]) for t, y in zip(flight.t, flight.y)])
    out = []
    for k in np.flatnonzero(inside[1:] != inside[:-1]):
        ta, tb, ya = float(flight.t[k]), float(flight.t[k + 1]), flight.y[k]
        lo, hi = ta, tb
        while hi - lo > 1e-4:
            mid = 0.5 * (lo + hi)
            r, _ = kepler(mu, ya[:3], ya[3:6], mid - ta)
            if _inside(model, epoch, kind, body, mid, r) == inside[k]:
                lo = mid
            else:
                hi = mid
        out.append((0.5 * (lo + hi), "exit" if inside[k] else "entry"))
    return out


def _located(flight, kind, body):
    out = []
    for i in range(len(flight.t)):
        slot = flight.event_slot(i)
        if slot is not None and slot.tag == kind and slot.name.endswith(" " + body):
            out.append((float(flight.t[i]), slot.name.split(" ")[1]))
    return out


def _fine_flight(t_start, duration, state, epoch):
    """The case flown for ``duration`` from ``state`` at ``t_start`` s after its epoch, every second recorded."""
    text = TEXT.replace("duration: 2 d", f"duration: {duration} s").replace("interval: 10 min", "interval: 1 s")
    text = text.replace("epoch: 1973-06-15T00:00:00 TDB", f"epoch: {epochs.iso(epoch + t_start, 'TDB', 6)}")
    state = [float(x) for x in state]
    text = text.replace("  position: [1838000.0 m, 0 m, 0 m]\n  velocity: [0 m/s, 862.6 m/s, 1494.1 m/s]",
                        f"  position: [{state[0]!r} m, {state[1]!r} m, {state[2]!r} m]\n"
                        f"  velocity: [{state[3]!r} m/s, {state[4]!r} m/s, {state[5]!r} m/s]")
    case = _case(text)
    from workbench.engine.flight import FlightModel

    model = FlightModel(case)
    flight = model.fly(dict(case.inputs))
    assert flight.ok, flight.message
    return model, flight, float(case.inputs["epoch"])


@pytest.mark.parametrize("window", ["moon", "earth"])
def test_located_crossings_agree_with_the_sampled_line_of_sight_model(mode_result, window):
    """Every located entry and exit of the Moon's umbra and penumbra, of the occultation by
    the Moon and (on June 15, 21:30 TDB) of the Earth's penumbra lies within 1 s of the
    crossing of the sampled line-of-sight model (measured at most 4.7e-5 s for the Moon's
    cones, 8.3e-5 s for the Earth's penumbra), and the model has no crossing the engine
    missed. Windows: 3 h from the start (one revolution of 2.9 h: an entry and an exit of
    each of the three lunar cones), and 76 800-81 000 s (the Earth's penumbra)."""
    f0 = mode_result.final_flight
    epoch = float(f0.epoch)
    t_start, duration = (0.0, 10800.0) if window == "moon" else (76800.0, 4200.0)
    i = int(np.argmin(np.abs(f0.t - t_start)))
    assert f0.t[i] == pytest.approx(t_start)
    model, flight, ep = _fine_flight(t_start, duration, f0.y[i], epoch)
    cones = ([("umbra", "moon"), ("penumbra", "moon"), ("occultation", "moon")] if window == "moon"
             else [("penumbra", "earth"), ("umbra", "earth")])
    worst, count = 0.0, 0
    for kind, body in cones:
        located = _located(flight, kind, body)
        sampled = _sampled_crossings(model, flight, ep, kind, body)
        assert [w for _, w in located] == [w for _, w in sampled], (kind, body)
        for (t_l, _), (t_s, _) in zip(located, sampled):
            worst = max(worst, abs(t_l - t_s))
            count += 1
    assert count >= (6 if window == "moon" else 2)
    assert worst < 1.0, worst


def test_quikie_against_the_quartic_on_circular_orbits():
    """A circular orbit 2000 km above the Moon at 85 degrees to the Sun's path, the Sun moving
    in that plane at 0.9856 deg/day, the node fixed: QUIKIE's time to the next shadow season
    (TF1, 103.95 d) and shadow-free time (TF2, 126.73 d) agree with the season found by
    bisecting, on the Sun's longitude, where SHORB2's quartic starts and stops finding umbra
    crossings, within 1 s (measured 0.015 s and 0.05 s: QUIKIE's delta_c = asin(R/a) -
    alpha is the cone's edge exactly). At 20 degrees the orbit is shadowed on every
    revolution (QUIKIE's 999.9, None here) and the quartic finds the umbra at every Sun
    longitude sampled."""
    R, A, d = R_MOON, R_MOON + 2000e3, 1.496e11
    node, rate, psi0 = math.radians(10.0), math.radians(0.9856) / 86400.0, math.radians(60.0)

    def shadowed(t, inc):
        psi = psi0 + rate * t
        P = np.array([math.cos(node), math.sin(node), 0.0])
        Q = np.array([-math.sin(node) * math.cos(inc), math.cos(node) * math.cos(inc), math.sin(inc)])
        sun = d * np.array([math.cos(psi), math.sin(psi), 0.0])
        return any(c.kind == "umbra" for c in S.orbit_shadow(A, 0.0, P, Q, sun, R))

    inc = math.radians(85.0)
    tf1, tf2, season = S.quikie(A, inc, psi0 - node, rate, R, d)
    assert not season

    def edge(lo, hi):
        a = shadowed(lo, inc)
        assert shadowed(hi, inc) != a
        while hi - lo > 1e-3:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if shadowed(mid, inc) == a else (lo, mid)
        return 0.5 * (lo + hi)

    day = 86400.0
    start = edge(103.0 * day, 105.0 * day)
    end = edge(159.0 * day, 161.0 * day)
    nxt = edge(286.0 * day, 287.0 * day)
    assert abs(start - tf1) < 1.0
    assert abs((nxt - end) - tf2) < 1.0
    # inside the season, TF1 is minus the time to its end
    tf1_in, _, season_in = S.quikie(A, inc, psi0 - node + rate * (start + 10 * day), rate, R, d)
    assert season_in and abs(-tf1_in - (end - start - 10 * day)) < 1.0
    low = math.radians(20.0)
    assert S.quikie(A, low, psi0 - node, rate, R, d) == (None, None, True)
    assert all(shadowed(k * 9.0 * day, low) for k in range(40))


def test_mode_block_orbit_arcs_and_days(mode_result):
    """The mode on the two-day case: 20 located umbra passages of the Moon (about 38 min
    each), the Earth's penumbra once on June 15; SHORB2's arcs on the osculating conic of
    each revolution match the located umbra passages within 5 s (measured 2.7 s: the conic
    leaves the flight by the L1 field's and the Earth's pull within a revolution); the days
    with shadows are June 15 and 16, each with 10 umbra arcs; QUIKIE finds this orbit (37
    degrees to the Sun's path, 100 km above the Moon) shadowed on every revolution."""
    b = mode_result.block
    umbra = [p for p in b["passages"] if p["kind"] == "umbra" and p["body"] == "moon"]
    assert len(umbra) == 20 and all(p["complete"] for p in umbra)
    assert all(2250.0 < p["duration"] < 2350.0 for p in umbra)
    earth = [p for p in b["passages"] if p["body"] == "earth"]
    assert [p["kind"] for p in earth] == ["penumbra"] and 77000 < earth[0]["entry"] < 78000
    arcs = [a for a in b["orbit_arcs"] if a["kind"] == "umbra"]
    assert len(arcs) == len(umbra)
    for a, p in zip(arcs, umbra):
        assert abs(a["entry"] - p["entry"]) < 5.0 and abs(a["exit"] - p["exit"]) < 5.0
    days = b["orbit_days"]
    assert [d["date"] for d in days] == ["1973-06-15", "1973-06-16"]
    assert [d["umbra"]["arcs"] for d in days] == [10, 10]
    assert sum(d["umbra"]["total"] for d in days) == pytest.approx(sum(a["duration"] for a in arcs))
    assert "penumbra earth" in b["days"][0] and "penumbra earth" not in b["days"][1]
    assert b["quikie"]["always_shadowed"]


def test_by_day_groups_arcs_by_calendar_day():
    """Arcs entering on a day count for that day (UTC), their totals and the longest."""
    ep = 0.0  # J2000 TDB: 2000-01-01T11:58:55.816 UTC
    arcs = [("umbra", 0.0, 100.0), ("umbra", 3600.0, 3900.0), ("penumbra", 86400.0, 86410.0)]
    days = S.by_day(arcs, ep)
    assert days == [{"date": "2000-01-01", "umbra": {"arcs": 2, "total": 400.0, "longest": 300.0}},
                    {"date": "2000-01-02", "penumbra": {"arcs": 1, "total": 10.0, "longest": 10.0}}]
