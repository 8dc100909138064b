"""MAESTRO's tracking and lighting outputs along the case's flight (VISIB, DOPLER, VIEW and
SUNMIN, CR-132910 l. 3067-3142, 8006-8045, 9080-9242; inventory 5.2, 5.3, 5.11), computed by
:mod:`workbench.tracking`.

The case's trajectory is flown once by the engine; its records (exact integrator states:
give ``output: {interval: ...}`` for a regular grid) are joined by cubic Hermite
interpolation of position and velocity, sampled every ``step`` for the windows, whose edges
are then found by Brent's method on the interpolated positions. The case's section::

    tracking:
      stations: [manual]          # Table I's eight sites; or mappings {name, latitude,
                                  #   longitude[, radius]} (geocentric, east longitude)
      min_elevation: 0 deg        # the visibility mask
      occulting: [moon]           # bodies that may hide the spacecraft (from the ephemeris)
      step: 60 s                  # sampling of the windows
      history_step: 10 min        # the history's spacing (records at least this far apart)
      carriers: [1.36e8, 4.0e8]   # Hz: CAR1, CAR2 (Table I loc. 408-409)
      lighting: [earth, moon]     # VIEW's lit percent of these disks
      reorientation_time: 12 h    # SUNMIN: the spin axis turns from spin_axis_from to
      spin_axis_from: [1, 0, 0]   #   spin_axis_to at this time (vectors in the case's frame)
      spin_axis_to: [0, 1, 0]

The block: per station the visibility windows (rise and set times from the case's start,
their causes, the greatest elevation), the time in each 10-degree bin (VISIB's KEL), the
occultations; the history of elevation, azimuth, bin, range, range rate and the carriers'
one-way Doppler shifts; the lit percent of each ``lighting`` body; SUNMIN's angle.
"""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.plugin import IR, IV, Key, Section
from workbench.sun_angles import sun_min

from .common import result, vec

plugin_api = "1.0"


def parse_stations(raw) -> list:
    """The stations of the section: ``manual`` (Table I's eight) and mappings {name,
    latitude, longitude[, radius]} (bare numbers in deg and km). ValueError names the item."""
    from workbench.tracking import MANUAL_STATIONS, R_EARTH, Station
    from workbench.units import UnitError, parse_value

    if isinstance(raw, (str, dict)):
        raw = [raw]
    if not isinstance(raw, list) or not raw:
        raise ValueError("expected a list of stations (`manual` or mappings {name, latitude, longitude}), "
                         f"got {raw!r}")
    out = []
    for k, item in enumerate(raw):
        if item == "manual":
            out.extend(MANUAL_STATIONS)
            continue
        if not isinstance(item, dict):
            raise ValueError(f"item {k + 1}: expected `manual` or a mapping {{name, latitude, longitude[, radius]}}, "
                             f"got {item!r}")
        unknown = set(item) - {"name", "latitude", "longitude", "radius"}
        if unknown or not {"name", "latitude", "longitude"} <= set(item):
            raise ValueError(f"item {k + 1}: keys are name, latitude, longitude, radius (name, latitude and "
                             f"longitude required); got {', '.join(map(str, item))}")
        try:
            lat = parse_value(item["latitude"], "deg")
            lon = parse_value(item["longitude"], "deg")
            rad = parse_value(item["radius"], "km") if "radius" in item else R_EARTH
        except UnitError as exc:
            raise ValueError(f"item {k + 1} ({item['name']}): {exc}") from None
        if not -math.pi / 2 <= lat <= math.pi / 2:
            raise ValueError(f"item {k + 1} ({item['name']}): latitude: expected -90 to 90 deg, "
                             f"got {math.degrees(lat):g}")
        if not rad > 0:
            raise ValueError(f"item {k + 1} ({item['name']}): radius: expected a value > 0 km")
        out.append(Station(str(item["name"]), lat, lon, rad))
    names = [s.name for s in out]
    if len(set(names)) != len(names):
        raise ValueError(f"the station names repeat: {', '.join(names)}")
    return out


def _names(raw, key: str, choices) -> list[str]:
    if isinstance(raw, str):
        raw = [raw]
    if not isinstance(raw, list) or any(b not in choices for b in raw):
        raise ValueError(f"expected a list of bodies from {', '.join(choices)}, got {raw!r}")
    return list(raw)


def _carriers(raw) -> list[float]:
    from workbench.units import UnitError, parse_value

    if not isinstance(raw, list) or not raw:
        raise ValueError(f"expected a list of carrier frequencies (Hz), got {raw!r}")
    try:
        out = [parse_value(c, "1") for c in raw]  # Hz, bare numbers (the units have no Hz)
    except UnitError as exc:
        raise ValueError(str(exc)) from None
    if any(not f > 0 for f in out):
        raise ValueError(f"expected frequencies > 0 Hz, got {raw!r}")
    return out


def _check(values, fail):
    from workbench.constants import BODIES

    for key, parse in (("stations", parse_stations), ("carriers", _carriers),
                       ("occulting", lambda v: _names(v, "occulting", ("moon", "mars", "venus", "mercury", "jupiter"))),
                       ("lighting", lambda v: _names(v, "lighting", tuple(BODIES)))):
        try:
            parse(values[key])
        except ValueError as exc:
            fail(key, str(exc))
    given = [values[k] is not None for k in ("reorientation_time", "spin_axis_from", "spin_axis_to")]
    if any(given) and not all(given):
        fail("reorientation_time", "SUNMIN needs reorientation_time, spin_axis_from and spin_axis_to together")


SECTION = Section("tracking", "Tracking and lighting (VISIB, DOPLER, VIEW, SUNMIN)", (
    Key("stations", type="list", default=["manual"],
        doc="`manual` (Table I's eight sites) and/or mappings {name, latitude, longitude[, radius]}: geocentric "
            "latitude and east longitude (deg), radius (km, default RE 6378.14 km)"),
    Key("min_elevation", unit="deg", low=-math.pi / 2, high=math.pi / 2, default=0.0,
        doc="the elevation mask of the windows"),
    Key("occulting", type="list", default=["moon"], doc="bodies that may hide the spacecraft (VISIB's JC test)"),
    Key("moon_radius", unit="km", low=0.0, strict_low=True, default=1.73809e6,
        doc="radius of an occulting body (Table I loc. 122, the Moon's)"),
    Key("step", unit="s", low=0.0, strict_low=True, default=60.0, doc="sampling of the windows; their edges are "
        "refined by Brent's method, a window shorter than this may be missed"),
    Key("history_step", unit="s", low=0.0, strict_low=True, default=600.0,
        doc="least spacing of the history's records"),
    Key("carriers", type="list", default=[1.36e8, 4.0e8], doc="carrier frequencies, Hz (CAR1, CAR2: Table I loc. "
        "408-409)"),
    Key("etc", unit="s", doc="ET - UT; default MAESTRO's 38.66 + 0.0025921 (JD - 2440000) s"),
    Key("lighting", type="list", default=["earth", "moon"], doc="bodies whose lit percent VIEW gives"),
    Key("reorientation_time", unit="s", low=0.0, doc="SUNMIN: the time of the reorientation, from the case's start"),
    Key("spin_axis_from", type="vector", doc="SUNMIN: the spin axis before (the case's frame)"),
    Key("spin_axis_to", type="vector", doc="SUNMIN: the spin axis after"),
), doc="Station visibility windows with VISIB's elevation bins and lunar occultation, range rate and Doppler "
       "shifts (DOPLER), the sunlit part of the planets' disks (VIEW) and SUNMIN's least spin-axis-to-Sun angle, "
       "along the case's flight.",
    owner="wb-builtin", manual="CR-132910 l. 3067-3142, 8006-8045, 9080-9242", template="{stations: [manual]}",
    check=_check)



class Track:
    """The case's flight, Earth-centred in the ephemeris's frame, by cubic Hermite
    interpolation of its records."""

    def __init__(self, model, flight, epoch: float):
        from scipy.interpolate import CubicHermiteSpline

        t = np.asarray(flight.t, float)
        y = np.asarray(flight.y, float)
        keep = np.append(np.diff(t) > 0.0, True)  # an event's record repeats its step's time: keep the last
        self.t, r, v = t[keep], y[keep, IR:IR + 3].copy(), y[keep, IV:IV + 3].copy()
        for i, idx in enumerate(np.flatnonzero(keep)):
            c = flight.center_at(int(idx))
            if c != "earth":
                from workbench.tracking import earth_centred

                s = earth_centred(model.ephemeris, c, epoch + self.t[i])
                r[i] += s[:3]
                v[i] += s[3:]
        self.r, self.v, self.epoch = r, v, epoch
        self.spline = CubicHermiteSpline(self.t, r, v)

    def position(self, t_abs: float) -> np.ndarray:
        return self.spline(t_abs - self.epoch)


def analyse(case, model, flight, spec: dict) -> dict:
    """The tracking block of the flight (SI; times from the case's start)."""
    from workbench import tracking as T
    from workbench.tracking import earth_centred

    eph = model.ephemeris
    if eph is None:
        raise ValueError("the tracking mode needs the case's ephemeris (model.ephemeris) for the Moon and the Sun")
    frame = eph.frame
    if frame not in T.FRAMES:
        raise ValueError(f"model.ephemeris.frame: the tracking geometry takes {', '.join(T.FRAMES)}; got {frame!r}")
    if case.dimensions != 3:
        raise ValueError("the tracking mode needs a three-dimensional case")
    epoch = float(case.inputs.get("epoch", 0.0))
    stations = parse_stations(spec["stations"])
    occ = spec["occulting"]
    etc = spec["etc"]
    track = Track(model, flight, epoch)
    t_end = float(track.t[-1])
    rel = np.unique(np.append(np.arange(0.0, t_end, spec["step"]), t_end))

    def occulting(t):
        return [(b, earth_centred(eph, b, t)[:3], T.body_radius(b, spec["moon_radius"])) for b in occ]

    sky = T.Sky(epoch + rel, track.position, frame, etc, occulting)
    per = {}
    for st in stations:
        ws = T.station_windows(sky, st, spec["min_elevation"])
        rows = []
        for w in ws:
            ts = np.linspace(w.start, w.end, 41)
            el = max(T.look(st, to)[0] for to in (sky.at(t)[0] for t in ts))
            rows.append({"rise": w.start - epoch, "set": w.end - epoch, "duration": w.end - w.start,
                         "rise_cause": w.start_cause, "set_cause": w.end_cause, "max_elevation": el})
        per[st.name] = {
            "latitude": st.latitude, "longitude": st.longitude, "radius": st.radius, "windows": rows,
            "visible_time": sum(r["duration"] for r in rows),
            "bin_durations": T.bin_durations(sky, st),
            "occultations": {b: [{"start": w.start - epoch, "end": w.end - epoch} for w in
                                 T.occultations(sky, st, b, spec["min_elevation"])] for b in occ},
        }
    block = {"frame": frame, "stations": per, "min_elevation": spec["min_elevation"], "step": spec["step"],
             "samples": len(rel), "flight_end": t_end, "record_spacing_max": float(np.max(np.diff(track.t))),
             "carriers": spec["carriers"], "history": history(track, eph, stations, spec, frame, epoch),
             "units": "SI: m, m/s, s, rad, Hz; times from the case's start; lit in percent"}
    if spec["reorientation_time"] is not None:
        t = epoch + spec["reorientation_time"]
        if not 0.0 <= spec["reorientation_time"] <= t_end:
            raise ValueError(f"reorientation_time: {spec['reorientation_time']:g} s is outside the flight "
                             f"(0 to {t_end:g} s)")
        sun = earth_centred(eph, "sun", t)[:3] - track.position(t)
        a, b = np.asarray(spec["spin_axis_from"], float), np.asarray(spec["spin_axis_to"], float)
        block["reorientation"] = {"time": spec["reorientation_time"], "from": vec(a), "to": vec(b),
                                  "sun_direction": vec(sun / np.linalg.norm(sun)),
                                  "sun_angle_min": sun_min(a, b, sun)}
    return block


def history(track: Track, eph, stations, spec: dict, frame: str, epoch: float) -> dict:
    """The records at least ``history_step`` apart: each station's view (DOPLER's range
    rate from the record's exact velocity) and VIEW's lit percent of the ``lighting`` bodies."""
    from workbench import tracking as T
    from workbench.tracking import earth_centred

    pick, last = [], -math.inf
    for i, t in enumerate(track.t):
        if t - last >= spec["history_step"] * (1.0 - 1e-9) or i == len(track.t) - 1:
            pick.append(i)
            last = t
    occ = spec["occulting"]
    fields = ("elevation", "azimuth", "bin", "range", "range_rate", "occulted_by", "visible")
    out = {"t": [], "stations": {s.name: {k: [] for k in fields + ("doppler",)} for s in stations},
           "lit_percent": {b: [] for b in spec["lighting"]}}
    for i in pick:
        t = epoch + track.t[i]
        r, v = track.r[i], track.v[i]
        bodies = {b: earth_centred(eph, b, t)[:3] for b in set(occ) | set(spec["lighting"]) | {"sun"} if b != "earth"}
        bodies["earth"] = np.zeros(3)
        views = T.station_view(t, r, v, stations, frame, spec["etc"],
                               [(b, bodies[b], T.body_radius(b, spec["moon_radius"])) for b in occ],
                               spec["min_elevation"])
        out["t"].append(float(track.t[i]))
        for s, w in zip(stations, views):
            row = out["stations"][s.name]
            for k in fields:
                row[k].append(getattr(w, k))
            row["doppler"].append([float(T.doppler_shift(w.range_rate, f)) for f in spec["carriers"]])
        for b in spec["lighting"]:
            try:
                lit = 100.0 * T.lit_fraction(bodies[b] - r, bodies[b] - bodies["sun"],
                                             T.body_radius(b, spec["moon_radius"]))
            except ValueError:
                lit = None
            out["lit_percent"][b].append(lit)
    return out


class TrackingMode:
    """Tracking and lighting along the case's flight."""

    description = ("tracking and lighting (MAESTRO VISIB, DOPLER, VIEW, SUNMIN): station visibility windows with "
                   "elevation bins and lunar occultation, range rate and Doppler, lit disks, the least Sun angle of a "
                   "reorientation, along the case's flight")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "tracking" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        from workbench.engine.flight import FlightModel

        t0 = time.perf_counter()
        spec = dict(case.sections["tracking"])
        spec["carriers"] = _carriers(spec["carriers"])
        model = FlightModel(case, registry)
        flight = model.fly(dict(case.inputs))
        if not flight.ok:
            return result(case, "tracking", "failed", f"tracking: the flight failed: {flight.message}", t0, {},
                          flight, 1)
        try:
            block = analyse(case, model, flight, spec)
        except ValueError as exc:
            return result(case, "tracking", "failed", f"tracking: {exc}", t0, {}, flight, 1)
        n = sum(len(s["windows"]) for s in block["stations"].values())
        occ = sum(len(w) for s in block["stations"].values() for w in s["occultations"].values())
        msg = (f"tracking over {block['flight_end'] / 3600:.4g} h: {n} visibility windows at "
               f"{len(block['stations'])} stations, {occ} occultations; "
               + ", ".join(f"{k} {v['visible_time'] / 3600:.3g} h" for k, v in block["stations"].items()))
        if "reorientation" in block:
            msg += f"; SUNMIN {math.degrees(block['reorientation']['sun_angle_min']):.3f} deg"
        return result(case, "tracking", "completed", msg, t0, block, flight, 1)
