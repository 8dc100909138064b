"""MAESTRO's time systems and reference frames, for scripts and the force models.

Time (CR-132910 l. 816, 1445-1450, 5343; inventory sec. 4.6): MAESTRO's "modified Julian
date" is **JD - 2400000** (not the modern JD - 2400000.5); ET - UT defaults to
``38.66 + 0.0025921 (JD - 2440000)`` s unless given. Ephemeris-time quantities
(precession, nutation, the body frames) take the MJD on the TDB (ET) scale, the Greenwich
hour angle the MJD on UT.

Frames: every matrix M takes components in the first frame to the second, v_B = M v_A;
the integration frame is EME1950 (Earth mean equator and equinox of 1950.0). The models
are MAESTRO's, compiled in :mod:`workbench.kernels.frames` (see there for the equations
and the printing errors corrected). Alongside them, the modern frames: J2000 (the mean
equator and equinox of J2000.0, FK5-like) from EME1950 by JPL's B1950 definition (the
rotation that the DE ephemerides' EME1950 versions use, Standish 1982: ``z =
1153.04066200330"``, ``theta = 1002.26108439117"``, ``zeta = 1152.84248596724"``), and
the ICRF from J2000 by the IAU 2000 frame bias (``erfa.bp00``).
"""

from __future__ import annotations

import math

import erfa
import numpy as np

from .kernels import frames as _k

MJD_OFFSET = 2400000.0  # MAESTRO's MJD = JD - 2400000
ARCSEC = math.pi / 180.0 / 3600.0


def mjd(jd: float) -> float:
    """MAESTRO's modified Julian date of a Julian date."""
    return jd - MJD_OFFSET


def julian_date(mjd_: float) -> float:
    return mjd_ + MJD_OFFSET


def mjd_from_calendar(year: int, month: int, day: int, hour: int = 0, minute: int = 0, second: float = 0.0) -> float:
    """MAESTRO's MJD of a Gregorian calendar date (DATE), through ``erfa.cal2jd``."""
    jd0, jd1 = erfa.cal2jd(year, month, day)
    return float(jd0 - MJD_OFFSET + jd1 + (hour + (minute + second / 60.0) / 60.0) / 24.0)


def calendar(mjd_: float) -> tuple[int, int, int, int, int, float]:
    """(year, month, day, hour, minute, second) of a MAESTRO MJD (CALEND), via ``erfa.jd2cal``."""
    y, m, d, f = erfa.jd2cal(MJD_OFFSET, mjd_)
    s = float(f) * 86400.0
    h = int(s // 3600.0)
    mi = int((s - 3600.0 * h) // 60.0)
    return int(y), int(m), int(d), h, mi, s - 3600.0 * h - 60.0 * mi


def et_minus_ut(mjd_: float, etc: float | None = None) -> float:
    """ET - UT (s): the input ETC, or MAESTRO's default 38.66 + 0.0025921 (JD - 2440000) (l. 816)."""
    if etc is not None:
        return float(etc)
    return 38.66 + 0.0025921 * (mjd_ - 40000.0)


def mjd_from_tdb_seconds(tdb_s: float) -> float:
    """MAESTRO MJD (TDB) of the workbench's internal time, TDB seconds past J2000."""
    return 51545.0 + tdb_s / 86400.0


def days_since_1950(mjd_: float) -> float:
    """d of the printed series: days since 1950.0 (JD 2433282.4235)."""
    return mjd_ + MJD_OFFSET - _k.B1950_JD


def precession(mjd_tdb: float) -> np.ndarray:
    """EME1950 -> Earth mean equator and equinox of date (M50MDT, exact rotation product)."""
    return _k.precession(days_since_1950(mjd_tdb) / 36525.0)


def precession_expanded(mjd_tdb: float) -> np.ndarray:
    """The printed power-series form of :func:`precession` (M50MDT)."""
    return _k.precession_expanded(days_since_1950(mjd_tdb) / 36525.0)


def nutation_angles(mjd_tdb: float) -> tuple[float, float]:
    """(delta psi, delta epsilon) rad: NUTAIT's nutation in longitude and obliquity."""
    return _k.nutation_angles(days_since_1950(mjd_tdb))


def nutation(mjd_tdb: float) -> np.ndarray:
    """Earth mean -> true equator and equinox of date (NUTAIT)."""
    return _k.nutation(days_since_1950(mjd_tdb))


def mean_obliquity(mjd_tdb: float) -> float:
    """NUTAIT's mean obliquity of date (rad)."""
    return math.radians(_k.fundamental_arguments(days_since_1950(mjd_tdb))[5])


def obliquity(mjd_tdb: float) -> float:
    """OBLTY's obliquity of the ecliptic (rad)."""
    return _k.obliquity(mjd_tdb + MJD_OFFSET - _k.NEWCOMB_1900_JD)


def ecliptic_to_equator(mjd_tdb: float) -> np.ndarray:
    """OBLTY's B: mean ecliptic and equinox of date -> mean equator and equinox of date."""
    return _k.rot1(-obliquity(mjd_tdb))


def true_of_date(mjd_tdb: float) -> np.ndarray:
    """EME1950 -> Earth true equator and equinox of date, N A."""
    d = days_since_1950(mjd_tdb)
    return _k.nutation(d) @ _k.precession(d / 36525.0)


def greenwich_hour_angle(mjd_ut: float, etc: float | None = None) -> float:
    """GHA (rad, the true sidereal angle: the mean GHA plus the nutation in right ascension)
    at the UT MJD ``mjd_ut`` (M50EPM); the nutation at ET = UT + ``et_minus_ut``."""
    d = days_since_1950(mjd_ut + et_minus_ut(mjd_ut, etc) / 86400.0)
    return _k.greenwich_hour_angle(mjd_ut, d)


def earth_fixed(mjd_ut: float, etc: float | None = None) -> np.ndarray:
    """EME1950 -> Earth true equator and prime meridian (M50EPM)."""
    return _k.earth_fixed(mjd_ut, days_since_1950(mjd_ut + et_minus_ut(mjd_ut, etc) / 86400.0))


def moon_fixed(mjd_tdb: float) -> np.ndarray:
    """EME1950 -> the Moon's true equator and prime meridian with librations (M50LEQ)."""
    return _k.moon_fixed(days_since_1950(mjd_tdb))


def moon_rate(mjd_tdb: float) -> float:
    """The Moon's spin rate (rad/s), NUTATE eq. (17)."""
    return _k.moon_rate(days_since_1950(mjd_tdb))


def mars_fixed(mjd_tdb: float) -> np.ndarray:
    """EME1950 -> Mars true equator and prime meridian (M50JPM's linear model)."""
    return _k.planet_fixed(mjd_tdb, *_k.MARS_POLE, *_k.MARS_MERIDIAN)


def jupiter_fixed(mjd_tdb: float) -> np.ndarray:
    """EME1950 -> Jupiter's equator and (conventional) prime meridian (M50JPM)."""
    return _k.planet_fixed(mjd_tdb, *_k.JUPITER_POLE, *_k.JUPITER_MERIDIAN)


def body_fixed(body: str, mjd_tdb: float, etc: float | None = None) -> np.ndarray:
    """EME1950 -> the true equator and prime meridian of ``body`` (earth, moon, mars, jupiter)."""
    if body == "earth":
        return earth_fixed(mjd_tdb - et_minus_ut(mjd_tdb, etc) / 86400.0, etc)
    try:
        return {"moon": moon_fixed, "mars": mars_fixed, "jupiter": jupiter_fixed}[body](mjd_tdb)
    except KeyError:
        raise ValueError(f"body: MAESTRO has body frames for earth, moon, mars, jupiter; got {body!r}") from None


# JPL's EME1950 (B1950) -> J2000 (SPICE chgirf; Standish 1982)
EME1950_TO_J2000 = (_k.rot3(-1153.04066200330 * ARCSEC) @ _k.rot2(1002.26108439117 * ARCSEC)
                    @ _k.rot3(-1152.84248596724 * ARCSEC))
J2000_TO_ICRF = np.asarray(erfa.bp00(2451545.0, 0.0)[0]).T  # the frame bias: ICRF -> J2000 mean is rb
EME1950_TO_ICRF = J2000_TO_ICRF @ EME1950_TO_J2000
ICRF_TO_EME1950 = EME1950_TO_ICRF.T


def moon_true_equator(mjd_tdb: float) -> np.ndarray:
    """EME1950 -> the Moon's true equator and its ascending node on the ecliptic of date
    (M50LEQ without the turn tau' to the prime meridian; MAESTRO's KINPT 6 frame)."""
    d = days_since_1950(mjd_tdb)
    epsm, node, _ = _k.moon_angles(d)
    eps = math.radians(_k.fundamental_arguments(d)[5])
    return _k.rot1(epsm) @ _k.rot3(node + math.pi) @ _k.rot1(eps) @ _k.precession(d / 36525.0)


#: the integration frames (a case's ephemeris frame) with a fixed orientation
INTEGRATION_FRAMES = ("icrf", "ecliptic", "eme1950")


def integration_to_eme1950(frame: str) -> np.ndarray:
    """The fixed rotation from an integration frame (icrf, ecliptic of J2000: the ICRF
    turned by the IAU 1976 obliquity 84381.448", or eme1950) to EME1950."""
    if frame == "eme1950":
        return np.eye(3)
    if frame == "icrf":
        return ICRF_TO_EME1950
    if frame == "ecliptic":
        return ICRF_TO_EME1950 @ np.array(_k.rot1(-84381.448 * ARCSEC))
    raise ValueError(f"frame: expected an integration frame of fixed orientation ({', '.join(INTEGRATION_FRAMES)}), "
                     f"got {frame!r}")


#: output frames (MAESTRO's KOUTPT, l. 1011, 6468-6474, and the modern ones)
OUTPUT_FRAMES = ("icrf", "j2000", "eme1950", "mean-of-date", "true-of-date", "ecliptic-of-date",
                 "moon-true-equator", "body-fixed")


def output_matrix(frame: str, mjd_tdb: float, body: str = "earth", etc: float | None = None) -> np.ndarray:
    """EME1950 -> an output frame at the TDB MJD: icrf, j2000, eme1950 (KOUTPT 3),
    mean-of-date (M50MDT), true-of-date (KOUTPT 4), ecliptic-of-date (the mean ecliptic and
    equinox of date, KOUTPT 1), moon-true-equator, or body-fixed (``body``'s true equator
    and prime meridian, KOUTPT 2)."""
    if frame == "eme1950":
        return np.eye(3)
    if frame == "icrf":
        return EME1950_TO_ICRF
    if frame == "j2000":
        return EME1950_TO_J2000
    if frame == "mean-of-date":
        return precession(mjd_tdb)
    if frame == "true-of-date":
        return true_of_date(mjd_tdb)
    if frame == "ecliptic-of-date":
        return ecliptic_to_equator(mjd_tdb).T @ precession(mjd_tdb)
    if frame == "moon-true-equator":
        return moon_true_equator(mjd_tdb)
    if frame == "body-fixed":
        return body_fixed(body, mjd_tdb, etc)
    raise ValueError(f"frame: expected one of {', '.join(OUTPUT_FRAMES)}, got {frame!r}")
