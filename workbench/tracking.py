"""Tracking and lighting: station visibility (VISIB), range rate and Doppler (DOPLER) and the
sunlit part of a planet's disk (VIEW); MAESTRO, CR-132910 l. 3067-3142, 9080-9242, inventory
5.2, 5.3 and 5.11. The least spin-axis-to-Sun angle of a reorientation (SUNMIN, l. 8006-8045)
is :func:`workbench.sun_angles.sun_min`, shared with the targeting modes' POST.

Frames and time. Spacecraft states are Earth-centred in the case's frame (``icrf``, the DE
kernels' frame, or ``ecliptic``, the mean ecliptic and equinox of J2000) at TDB seconds past
J2000. They are taken to the Earth's true equator and prime meridian as MAESTRO does
(M50EPM, :func:`workbench.frames.earth_fixed`: the 1950 precession and nutation series and
its Greenwich hour angle), after the DE's EME1950 -> ICRF rotation. UT = TDB - (ET - UT),
MAESTRO's default ET - UT unless ``etc`` is given (l. 816).

Stations (OBSIT, SETUP2 step 17, l. 1284-1296, 7555-7558) are points on a sphere of the
Earth's radius RE = 6378.14 km (Table I loc. 114, l. 2418; MAESTRO does not say which
radius the sites get) at geocentric latitude and east longitude. The station's local frame
has x north, y west and z up (OBSROT). Elevation is measured from the station's local
horizontal (the plane normal to its geocentric radius, VISIB's El = 90 deg - angle(S, R_t));
azimuth from north through east.

Visibility: elevation above the mask (0 by default; VISIB's KEL = int(El / 10 deg) + 1 for
El > 0, else 0) and no occulting body (the Moon) on the line of sight. VISIB's test "R . S
>= s sqrt(r^2 - r_m^2)" (l. 9237) is the line of sight passing within r_m of the body's
centre on the station's side of the spacecraft; here the segment from the station to the
spacecraft must pass the body (:func:`occultation_margin`), which is the same whenever the
body is nearer to the spacecraft than the station is, and not only when the state is
centred on the occulting body (VISIB makes the test only then).

Range rate (DOPLER eq. (1)-(4)): XOB = XE - XOBS, V = DXE - DOBS in the Earth-fixed axes,
with DOBS = omega z x XOBS the station's velocity from the Earth's spin (omega the rate of
the Greenwich hour angle); RDOT = V . XOB / |XOB|. The printed shift DOP = (CAR2^2 - CAR1^2)
RDOT / C (eq. (5), l. 3137) has the dimension of Hz^2 and is not a Doppler formula; this
module gives the one-way first-order shift of a carrier f, -f RDOT / c, for each carrier.

SI throughout: m, m/s, rad, s, Hz.
"""

from __future__ import annotations

import math
from typing import Callable, NamedTuple, Sequence

import numpy as np

R_EARTH = 6378.14e3  # m, RE (Table I loc. 114, l. 2418)
R_MOON = 1738.09e3  # m, the Moon's radius (Table I loc. 122, l. 2422)
C_LIGHT = 299792458.0  # m/s
#: the spacecraft's carriers CAR1, CAR2 (Table I loc. 408-409, l. 2431-2432; the INPUT
#: table's CAR1 is 4.0095e8, l. 884)
CARRIERS = (1.36e8, 4.0e8)
FRAMES = ("icrf", "ecliptic")


class Station(NamedTuple):
    """A tracking site: geocentric latitude and east longitude (rad), radius (m)."""
    name: str
    latitude: float
    longitude: float
    radius: float = R_EARTH


def _site(name: str, lon_deg: float, lat_deg: float) -> Station:
    return Station(name, math.radians(lat_deg), math.radians(lon_deg))


#: The eight sites of Table I, OBSLON loc. 410-417 (l. 2432-2434) and OBSLAT loc. 480-487
#: (l. 2444-2446), degrees. The manual gives no names; these are the STDN sites nearest to
#: each (inventory 7.4, inferred).
MANUAL_STATIONS = (
    _site("johannesburg", 27.7072300, -25.7357820),
    _site("tananarive", 47.2021680, -18.9032240),
    _site("carnarvon", 113.716372, -24.7576070),
    _site("canberra", 148.956961, -35.4480090),
    _site("fairbanks", -147.511732, 64.8236430),
    _site("rosman", -82.8760930, 35.0138150),
    _site("greenbelt", -76.8429650, 38.8103660),
    _site("santiago", -70.6665190, -32.9759380),
)


def station_position(st: Station) -> np.ndarray:
    """XOBS: the site's position in the Earth's true equator and prime meridian, m."""
    cl = math.cos(st.latitude)
    return st.radius * np.array([cl * math.cos(st.longitude), cl * math.sin(st.longitude), math.sin(st.latitude)])


def station_rotation(st: Station) -> np.ndarray:
    """OBSROT: Earth-fixed components -> the site's local x north, y west, z up."""
    sl, cl = math.sin(st.latitude), math.cos(st.latitude)
    so, co = math.sin(st.longitude), math.cos(st.longitude)
    up = np.array([cl * co, cl * so, sl])
    north = np.array([-sl * co, -sl * so, cl])
    west = np.cross(up, north)
    return np.array([north, west, up])


def _mjd_tdb(t: float) -> float:
    from .frames import mjd_from_tdb_seconds

    return mjd_from_tdb_seconds(t)


def to_earth_fixed(t: float, frame: str = "icrf", etc: float | None = None) -> np.ndarray:
    """The matrix taking a vector in ``frame`` at TDB seconds ``t`` past J2000 to the Earth's
    true equator and prime meridian: M50EPM after the DE's ICRF -> EME1950 rotation."""
    from . import frames
    from .kernels.ephemeris import OBLIQUITY_J2000

    if frame not in FRAMES:
        raise ValueError(f"frame: the tracking geometry takes states in {', '.join(FRAMES)}; got {frame!r}")
    m = frames.body_fixed("earth", _mjd_tdb(t), etc) @ frames.ICRF_TO_EME1950
    if frame == "ecliptic":
        m = m @ frames._k.rot1(-OBLIQUITY_J2000)  # J2000 ecliptic -> ICRF
    return m


def earth_rate(t: float, etc: float | None = None) -> float:
    """omega, rad/s: the rate of MAESTRO's Greenwich hour angle at TDB seconds ``t``, a
    difference over 20 s of :func:`workbench.frames.greenwich_hour_angle` within one UT day:
    its series steps by 0.14" at 0h UT (omega 86400 s is not 360 deg + its daily 0.9856473460
    deg), which a difference across midnight would turn into a rate 4.7e-4 off (0.2 m/s of an
    equatorial station's speed)."""
    from .frames import et_minus_ut, greenwich_hour_angle

    m = _mjd_tdb(t)
    m -= et_minus_ut(m, etc) / 86400.0
    h = 20.0 / 86400.0
    into_day = m - 0.5 - math.floor(m - 0.5)  # MAESTRO's MJD is JD - 2400000: days begin at .5
    a = m - 0.5 * h if h <= into_day <= 1.0 - h else (m if into_day < h else m - h)
    d = greenwich_hour_angle(a + h, etc) - greenwich_hour_angle(a, etc)
    return math.remainder(d, 2.0 * math.pi) / 20.0


def elevation_bin(elevation: float) -> int:
    """VISIB's KEL: int(El / 10 deg) + 1 for El > 0, 0 otherwise."""
    return int(math.degrees(elevation) // 10.0) + 1 if elevation > 0.0 else 0


def occultation_margin(r_sc, r_station, r_body, radius: float) -> float:
    """The distance (m) by which the line of sight from the station to the spacecraft clears
    the body of ``radius`` centred at ``r_body`` (all positions in one frame): negative when
    the body hides the spacecraft. The segment's nearest point to the body's centre,
    clamped to the segment, so the margin is continuous in time."""
    r_sc, r_station, r_body = (np.asarray(a, float) for a in (r_sc, r_station, r_body))
    s = r_sc - r_station
    u = float(np.clip((r_body - r_station) @ s / (s @ s), 0.0, 1.0))
    return float(np.linalg.norm(r_station + u * s - r_body)) - radius


class StationView(NamedTuple):
    """One station's view of the spacecraft (SI): elevation and azimuth (rad), range (m),
    range rate (m/s, receding positive; NaN without a velocity), VISIB's bin, the occulting
    body (empty if none) and whether the spacecraft is visible."""
    name: str
    elevation: float
    azimuth: float
    range: float
    range_rate: float
    bin: int
    occulted_by: str
    visible: bool


def look(st: Station, r_fixed, v_fixed=None, omega: float = 0.0) -> tuple[float, float, float, float]:
    """(elevation, azimuth, range, range rate) of the spacecraft at Earth-fixed-axes position
    ``r_fixed`` with inertial velocity ``v_fixed`` in those axes (DOPLER eq. (1)-(4)), from
    the station ``st``; ``omega`` the Earth's spin rate, rad/s."""
    xobs = station_position(st)
    xob = np.asarray(r_fixed, float) - xobs
    rng = float(np.linalg.norm(xob))
    n, w, u = station_rotation(st) @ xob
    el = math.asin(max(-1.0, min(1.0, u / rng)))
    az = math.atan2(-w, n) % (2.0 * math.pi)
    rdot = math.nan
    if v_fixed is not None:
        dobs = omega * np.array([-xobs[1], xobs[0], 0.0])  # omega z x XOBS
        rdot = float((np.asarray(v_fixed, float) - dobs) @ xob) / rng
    return el, az, rng, rdot


def station_view(t: float, r, v=None, stations: Sequence[Station] = MANUAL_STATIONS, frame: str = "icrf",
                 etc: float | None = None, occulting: Sequence[tuple[str, object, float]] = (),
                 min_elevation: float = 0.0) -> list[StationView]:
    """Each station's view of the spacecraft at TDB seconds ``t`` past J2000 (VISIB, DOPLER).

    ``r``, ``v``: the spacecraft's Earth-centred position and velocity in ``frame`` (m, m/s;
    ``v`` may be None); ``occulting``: (name, Earth-centred position in ``frame``, radius)
    of the bodies that may hide it (the Moon); ``min_elevation`` the mask, rad. For the
    targeting modes' outputs: the views at a state and time."""
    m = to_earth_fixed(t, frame, etc)
    rf = m @ np.asarray(r, float)
    vf = None if v is None else m @ np.asarray(v, float)
    omega = earth_rate(t, etc) if v is not None else 0.0
    bodies = [(name, m @ np.asarray(rb, float), rad) for name, rb, rad in occulting]
    out = []
    for st in stations:
        el, az, rng, rdot = look(st, rf, vf, omega)
        hidden = next((name for name, rb, rad in bodies
                       if occultation_margin(rf, station_position(st), rb, rad) < 0.0), "")
        visible = el > min_elevation and not hidden
        out.append(StationView(st.name, el, az, rng, rdot, elevation_bin(el) if not hidden else 0, hidden, visible))
    return out


def body_radius(body: str, moon_radius: float = R_MOON) -> float:
    """m: RE for the Earth (Table I loc. 114), ``moon_radius`` for the Moon, else the
    workbench's radius of the body (:data:`workbench.constants.BODIES`)."""
    from .constants import BODIES

    return R_EARTH if body == "earth" else moon_radius if body == "moon" else BODIES[body][2]


def earth_centred(ephemeris, body: str, t: float) -> np.ndarray:
    """The body's Earth-centred state (m, m/s) at TDB seconds ``t`` from ``ephemeris``."""
    return ephemeris.state(body, "earth", float(t))


def views(t: float, r, v=None, ephemeris=None, center: str = "earth", stations: Sequence[Station] = MANUAL_STATIONS,
          etc: float | None = None, min_elevation: float = 0.0, occulting: Sequence[str] = ("moon",),
          moon_radius: float = R_MOON) -> list[dict]:
    """The stations' views of a state, JSON-ready, for the modes' outputs (POST's station
    elevations and azimuths at a firing, MCVERF l. 4676).

    ``t``: TDB seconds past J2000; ``r``, ``v`` (v may be None): the state about ``center``
    in the frame of ``ephemeris`` (a :class:`workbench.ephemerides.Ephemeris`, which also
    places ``center`` and the ``occulting`` bodies about the Earth; without one the state
    must be Earth-centred in the ICRF and nothing occults). Each dict: name, elevation,
    azimuth (rad), range (m), range_rate (m/s or None), bin (VISIB's KEL), occulted_by,
    visible."""
    r = np.asarray(r, float)
    v = None if v is None else np.asarray(v, float)
    frame, bodies = "icrf", []
    if ephemeris is not None:
        frame = ephemeris.frame

        if center != "earth":
            c = earth_centred(ephemeris, center, t)
            r = r + c[:3]
            v = None if v is None else v + c[3:]
        bodies = [(b, earth_centred(ephemeris, b, t)[:3], body_radius(b, moon_radius)) for b in occulting]
    elif center != "earth":
        raise ValueError(f"center: a state about {center!r} needs the ephemeris to place it about the Earth")
    out = []
    for w in station_view(t, r, v, stations, frame, etc, bodies, min_elevation):
        d = w._asdict()
        d["range_rate"] = None if math.isnan(w.range_rate) else w.range_rate
        out.append(d)
    return out


def doppler_shift(range_rate, carrier: float):
    """The one-way first-order Doppler shift (Hz) of a carrier ``carrier`` (Hz) received at
    a station from which the spacecraft recedes at ``range_rate`` (m/s): -f RDOT / c."""
    return -carrier * np.asarray(range_rate, float) / C_LIGHT


# --- visibility windows ----------------------------------------------------------------------
class Window(NamedTuple):
    """An interval (s) where a function of time is positive; the edges' causes ("start",
    "end" of the span, or the name of the function that crossed zero there)."""
    start: float
    end: float
    start_cause: str
    end_cause: str


def windows(times, parts: dict[str, Callable[[float], float]], samples: dict[str, np.ndarray] | None = None,
            tol: float = 1e-3) -> list[Window]:
    """The intervals of ``times``' span where every function of ``parts`` is positive,
    each edge found by Brent's method to ``tol`` s between samples of ``times`` (a window
    shorter than the sampling can be missed; sample finely enough for the geometry).
    ``samples``: the functions' values at ``times``, where already known."""
    from scipy.optimize import brentq

    times = np.asarray(times, float)

    def g(t):
        return min(f(t) for f in parts.values())

    def cause(t):
        return min(parts, key=lambda k: abs(parts[k](t)))

    if samples is None:
        vals = np.array([g(t) for t in times])
    else:
        vals = np.min(np.array([samples[k] for k in parts]), axis=0)
    out, start, start_cause = [], (float(times[0]) if vals[0] > 0 else None), "start"
    for k in range(1, len(times)):
        a, b = vals[k - 1] > 0, vals[k] > 0
        if a == b:
            continue
        te = brentq(g, times[k - 1], times[k], xtol=tol, rtol=4 * np.finfo(float).eps)
        if b:
            start, start_cause = te, cause(te)
        else:
            out.append(Window(start, te, start_cause, cause(te)))
            start = None
    if start is not None:
        out.append(Window(start, float(times[-1]), start_cause, "end"))
    return out


class Sky:
    """The spacecraft and the occulting bodies in the Earth's true equator and prime meridian
    along a trajectory: at the sample ``times`` (arrays, computed once) and at any time
    (:meth:`at`, for the windows' edges).

    ``position(t)``: the spacecraft's Earth-centred position in ``frame`` (m) at TDB seconds
    ``t`` past J2000; ``occulting(t)``: (name, Earth-centred position in ``frame``, radius)
    of each body that may hide it."""

    def __init__(self, times, position: Callable[[float], np.ndarray], frame: str = "icrf",
                 etc: float | None = None,
                 occulting: Callable[[float], Sequence[tuple[str, object, float]]] | None = None):
        self.times = np.asarray(times, float)
        self.position, self.frame, self.etc = position, frame, etc
        self.occulting = occulting or (lambda t: ())
        first = self.occulting(float(self.times[0]))
        self.names = [name for name, _, _ in first]
        self.radii = [float(rad) for _, _, rad in first]
        rows = [self.at(t) for t in self.times]
        self.r = np.array([r for r, _ in rows])
        self.bodies = [np.array([b[k] for _, b in rows]) for k in range(len(self.names))]

    def at(self, t: float) -> tuple[np.ndarray, list[np.ndarray]]:
        """(spacecraft, [each body]) Earth-fixed positions at ``t``."""
        m = to_earth_fixed(t, self.frame, self.etc)
        return m @ np.asarray(self.position(t), float), [m @ np.asarray(rb, float) for _, rb, _ in self.occulting(t)]


def _elevations(st: Station, r: np.ndarray) -> np.ndarray:
    s = r - station_position(st)
    up = station_rotation(st)[2]
    return np.arcsin(np.clip(s @ up / np.linalg.norm(s, axis=-1), -1.0, 1.0))


def _clearances(st: Station, r: np.ndarray, rb: np.ndarray, radius: float) -> np.ndarray:
    """occultation_margin over arrays of positions, divided by the range (an angle)."""
    xobs = station_position(st)
    s = r - xobs
    ss = np.einsum("ij,ij->i", s, s)
    u = np.clip(np.einsum("ij,ij->i", rb - xobs, s) / ss, 0.0, 1.0)
    return (np.linalg.norm(xobs + u[:, None] * s - rb, axis=-1) - radius) / np.sqrt(ss)


def station_windows(sky: Sky, st: Station, min_elevation: float = 0.0, tol: float = 1e-3) -> list[Window]:
    """The station's visibility windows along ``sky``: elevation above ``min_elevation``
    (rad) and no occulting body on the line of sight. The edges' causes: "horizon" (the
    mask) or the occulting body's name."""
    parts: dict[str, Callable[[float], float]] = {
        "horizon": lambda t: float(_elevations(st, sky.at(t)[0][None])[0]) - min_elevation}
    samples = {"horizon": _elevations(st, sky.r) - min_elevation}
    for k, name in enumerate(sky.names):
        def clear(t, k=k):
            r, bodies = sky.at(t)
            return float(_clearances(st, r[None], bodies[k][None], sky.radii[k])[0])
        parts[name] = clear
        samples[name] = _clearances(st, sky.r, sky.bodies[k], sky.radii[k])
    return windows(sky.times, parts, samples, tol)


def occultations(sky: Sky, st: Station, body: str, min_elevation: float = 0.0, tol: float = 1e-3) -> list[Window]:
    """The intervals where ``body`` (one of ``sky``'s occulting bodies) hides the spacecraft
    from the station while it is above ``min_elevation``."""
    k = sky.names.index(body)
    el = {"horizon": lambda t: float(_elevations(st, sky.at(t)[0][None])[0]) - min_elevation}
    parts = {"horizon": el["horizon"],
             body: lambda t: -float(_clearances(st, sky.at(t)[0][None], sky.at(t)[1][k][None], sky.radii[k])[0])}
    samples = {"horizon": _elevations(st, sky.r) - min_elevation,
               body: -_clearances(st, sky.r, sky.bodies[k], sky.radii[k])}
    return windows(sky.times, parts, samples, tol)


def bin_durations(sky: Sky, st: Station, tol: float = 1e-3) -> list[float]:
    """Seconds spent in each of VISIB's elevation bins 1-9 (0-10, ..., 80-90 deg) while
    visible: the windows above 10 (k - 1) deg less those above 10 k deg."""
    above = [sum(w.end - w.start for w in station_windows(sky, st, math.radians(10.0 * k), tol))
             for k in range(10)]
    return [above[k] - above[k + 1] for k in range(9)]


# --- VIEW (SUNMIN is workbench.sun_angles.sun_min) ---------------------------------------------
def lit_fraction(x, y, radius: float, alpha: float | None = None, sun_radius: float = 6.957e8) -> float:
    """VIEW (l. 9080-9199): the sunlit fraction (0 to 1) of a planet's disk seen from the
    spacecraft. ``x``: the vector from the spacecraft to the planet, ``y`` from the Sun to
    the planet (m); ``radius`` the planet's. ``alpha`` is the terminator's half-cone angle:
    the terminator is the circle x' = -r_e sin(alpha) beyond the planet's centre from the Sun
    (rad; default the umbra cone's, sin(alpha) = (R_sun - r_e) / |y|, the circle beyond
    which no part of the Sun is seen; 0 gives the geometric hemisphere).

    The disk is VIEW's: the visible cap x >= x_c = r_e sin(beta), sin(beta) = r_e / r,
    projected along the line of sight onto its base circle of radius r_c = r_e cos(beta).
    The terminator projects to the ellipse y = -x_s sin(theta) + r_s cos(theta) cos(phi),
    z = r_s sin(phi) (theta the spacecraft-planet-Sun angle, x_s = r_e sin(alpha), r_s =
    r_e cos(alpha)), visible where cos(phi) <= c* = -(x_c + x_s cos(theta)) / (r_s sin(theta));
    the lit limb is cos(psi) >= y_1 / r_c, y_1 = -(x_s + x_c cos(theta)) / sin(theta) (VIEW
    eq. (5)). The lit area follows from Green's theorem, A = 1/2 (integral of y dz - z dy),
    along the lit limb (psi from -psi_1 to psi_1) and the visible terminator (phi from phi_1
    to 2 pi - phi_1):

        A = r_c^2 psi_1 + x_s r_s sin(theta) sin(phi_1) + r_s^2 cos(theta) (pi - phi_1),

    psi_1 = acos(y_1 / r_c), phi_1 = acos(c*), both clamped to [0, pi]. This is VIEW's eq.
    (7) + (8) (their "cos(theta)/z" and "pi r^2/z" read /2) for every angle: VIEW's
    complement rule beyond 90 degrees is not needed.
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    r = float(np.linalg.norm(x))
    if r <= radius:
        raise ValueError(f"VIEW: the spacecraft is inside the planet (r = {r:.6g} m, radius {radius:.6g} m)")
    to_sc, to_sun = -x / r, -y / float(np.linalg.norm(y))
    theta = math.acos(max(-1.0, min(1.0, float(to_sc @ to_sun))))
    if alpha is None:
        alpha = math.asin(max(-1.0, min(1.0, (sun_radius - radius) / float(np.linalg.norm(y)))))
    xs, rs = radius * math.sin(alpha), radius * math.cos(alpha)
    xc = radius * radius / r
    rc = math.sqrt(max(radius * radius - xc * xc, 0.0))
    st, ct = math.sin(theta), math.cos(theta)

    def ratio(num, den):  # num / den clamped to [-1, 1], den >= 0 (its limit at den = 0)
        if den > 0.0 and abs(num) <= den:
            return num / den
        return 1.0 if num > 0 else -1.0

    c_star = ratio(-(xc + xs * ct), rs * st)
    q = ratio(-(xs + xc * ct), rc * st)
    phi1, psi1 = math.acos(c_star), math.acos(q)
    area = rc * rc * psi1 + xs * rs * st * math.sin(phi1) + rs * rs * ct * (math.pi - phi1)
    return min(1.0, max(0.0, area / (math.pi * rc * rc)))
