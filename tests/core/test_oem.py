"""The CCSDS OEM export (workbench.oem): the KVN layout of CCSDS 502.0-B-2 and the round trip
of times (to the microsecond the dates are written with) and states (to the 17 digits)."""

from types import SimpleNamespace

import numpy as np
import pytest

from workbench import astro, epochs, oem


def test_oem_of_a_flight_round_trip(tmp_path):
    """A two-body lunar orbit flown by the engine, exported and read back: times within
    1 microsecond (the dates' resolution), states within 1e-9 m, one segment about the Moon."""
    from workbench.case import loads_case
    from workbench.engine.flight import FlightModel

    case = loads_case("""
name: oem
epoch: 1972-01-01T00:00:00 TDB
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: moon
vehicle:
  stages:
    - duration: 7200 s
      mass: 100 kg
      steering: none
initial_state:
  position: [1.9e6 m, 0 m, 0 m]
  velocity: [0 m/s, 1400 m/s, 700 m/s]
output:
  interval: 600 s
""", "oem.yaml")
    flight = FlightModel(case).fly(dict(case.inputs))
    path = tmp_path / "orbit.oem"
    text = oem.write(path, flight, frame="icrf", object_name="RAE-B")
    lines = text.splitlines()
    assert lines[0] == "CCSDS_OEM_VERS = 2.0"
    for key in ("OBJECT_NAME = RAE-B", "CENTER_NAME = MOON", "REF_FRAME = ICRF", "TIME_SYSTEM = TDB",
                "START_TIME = 1972-01-01T00:00:00.000000", "STOP_TIME = 1972-01-01T02:00:00.000000"):
        assert key in lines, key
    segs = oem.read(path)
    assert len(segs) == 1
    t = segs[0]["tdb"] - flight.epoch
    assert len(t) >= 13 and np.all(np.diff(t) > 0)
    for tk, s in zip(t, segs[0]["states"]):
        i = int(np.argmin(np.abs(flight.t - tk)))
        assert abs(flight.t[i] - tk) < 1e-6
        assert np.abs(s - flight.y[i, :6]).max() < 1e-9 * max(1.0, np.abs(s).max())


def test_oem_segments_at_origin_shifts_and_arrays():
    """A change of centre starts a new segment (its own CENTER_NAME, START/STOP); repeated
    event records keep one line per time; the arrays form takes any trajectory."""
    t = np.array([0.0, 10.0, 20.0, 20.0, 30.0, 40.0])
    y = np.arange(36, dtype=float).reshape(6, 6) * 1e3
    fake = SimpleNamespace(t=t, y=np.hstack([y, np.zeros((6, 11))]), epoch=0.0,
                           center_at=lambda i: "earth" if i < 3 else "sun")
    segs = oem.read(__import__("io").StringIO(oem.write(None, fake)))
    assert [s["meta"]["CENTER_NAME"] for s in segs] == ["EARTH", "SUN"]
    assert [len(s["tdb"]) for s in segs] == [3, 3]
    assert segs[1]["meta"]["START_TIME"] == epochs.iso(20.0, "TDB", 6)[:-4]
    r0, v0 = np.array([7.0e6, 0, 0]), np.array([0, 7.6e3, 0])
    times = np.linspace(0, 3600, 7)
    states = np.hstack(astro.kepler(3.986004418e14, r0, v0, times))
    text = oem.write(None, times=times, states=states, epoch=epochs.parse("2030-01-01T00:00:00"), center="earth",
                     frame="EME2000")
    back = oem.read(__import__("io").StringIO(text))[0]
    assert back["meta"]["REF_FRAME"] == "EME2000"
    assert np.abs(back["states"] - states).max() < 1e-8
    with pytest.raises(ValueError, match=r"states must be \(n, 6\)"):
        oem.write(None, times=times, states=states[:, :3], center="earth")
