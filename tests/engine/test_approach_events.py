"""Closest and farthest approach (the ``approach`` plugin: MAESTRO's CRASH, KCRASH, KHIGH),
against the two-body conic's apsis times (workbench.astro) and the ephemeris."""

import math

import numpy as np
import pytest

from workbench import astro
from workbench.case import loads_case
from workbench.engine.flight import FlightModel

ORBIT = """
name: apsides
EPOCH
model:
  dimensions: 3
  EPHEMERIS
  forces:
    - use: point-mass
      body: CENTRAL
    - use: approach
      OPTIONS
  integrator: {use: dop853, rtol: 1.0e-12, atol: 1.0e-6}
vehicle:
  stages:
    - duration: DURATION
      mass: 100 kg
      steering: none
initial_state:
  position: POSITION
  velocity: VELOCITY
"""


def _case(options, central="earth", duration="40000 s", position="[7.0e6 m, 0 m, 0 m]",
          velocity="[1000 m/s, 8500 m/s, 1500 m/s]", epoch="", ephemeris=""):
    text = (ORBIT.replace("OPTIONS", options).replace("CENTRAL", central).replace("DURATION", duration)
            .replace("POSITION", position).replace("VELOCITY", velocity).replace("EPOCH", epoch)
            .replace("EPHEMERIS", ephemeris))
    return loads_case(text, "apsides.yaml")


def _conic(case):
    from workbench.constants import mu_of

    mu = mu_of(case.central_body)
    r0, v0 = np.array([7.0e6, 0, 0]), np.array([1000.0, 8500.0, 1500.0])
    el = astro.elements(mu, r0, v0)
    return mu, r0, v0, el, astro.period(mu, el)


def test_apsides_recorded_at_the_conics_times():
    """An Earth ellipse (e = 0.34) for 40000 s: the closest and farthest approaches are
    recorded where the conic's mean anomaly is 0 and pi (to 1e-5 s; measured 2.6e-8 and
    3.6e-8 s),
    at r = p/(1 + e) and p/(1 - e) (1e-3 m)."""
    case = _case("stop: none")
    mu, r0, v0, el, P = _conic(case)
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    n = 2 * math.pi / P
    M0 = el.mean_anomaly
    for tag, M_apsis, r_apsis in (("closest-approach", 0.0, el.p / (1 + el.e)),
                                  ("farthest-approach", math.pi, el.p / (1 - el.e))):
        times = flight.event_times(tag)
        want = [((M_apsis - M0) % (2 * math.pi) + 2 * math.pi * k) / n for k in range(5)]
        want = [w for w in want if w < 40000.0]
        assert len(times) == len(want) >= 1, (tag, times, want)
        assert np.abs(times - np.array(want)).max() < 1e-5
        for i in flight.event_records(tag):
            assert np.linalg.norm(flight.y[i, :3]) == pytest.approx(r_apsis, abs=1e-3)


def test_stop_at_closest_approach_ends_the_flight_normally():
    """stop: closest (KCRASH 2) ends the flight, ok, at the first periapsis."""
    case = _case("stop: closest")
    mu, r0, v0, el, P = _conic(case)
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    t_p = ((0.0 - el.mean_anomaly) % (2 * math.pi)) / (2 * math.pi / P)
    assert flight.final_t == pytest.approx(t_p, abs=1e-5)
    assert np.linalg.norm(flight.final_y[:3]) == pytest.approx(el.p / (1 + el.e), abs=1e-3)


def test_closest_approach_to_another_body():
    """A lunar orbit's closest and farthest approaches to the Earth (DE421): at each event
    the relative radial rate D . W vanishes (|D . W| / (|D| |W|) < 1e-9 rad)."""
    case = _case("body: earth", central="moon", duration="1 d", position="[1.9e6 m, 0 m, 0 m]",
                 velocity="[0 m/s, 1400 m/s, 700 m/s]", epoch="epoch: 1973-06-15T00:00:00 TDB",
                 ephemeris="ephemeris: {use: jpl-de, frame: icrf}")
    model = FlightModel(case)
    flight = model.fly(dict(case.inputs))
    assert flight.ok, flight.message
    eph = model.ephemeris
    for tag in ("closest-approach", "farthest-approach"):
        rec = flight.event_records(tag)
        assert len(rec) >= 5
        for i in rec:
            b = eph.state("earth", "moon", flight.epoch + flight.t[i], "icrf")
            D, W = flight.y[i, :3] - b[:3], flight.y[i, 3:6] - b[3:]
            assert abs(D @ W) / (np.linalg.norm(D) * np.linalg.norm(W)) < 1e-9
