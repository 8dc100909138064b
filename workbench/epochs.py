"""Epochs: one internal time, seconds of TDB past J2000 (JD 2451545.0 TDB).

Cases give a departure epoch as an ISO date in a time scale (TDB by default; UTC and TT
convert through pyerfa, the IAU's SOFA routines: UTC -> TAI with the leap seconds,
TAI -> TT = TAI + 32.184 s, TT -> TDB with ``erfa.dtdb``'s series, geocentre), or as
NBODY gave it (TN D-7543, l. 1359-1364): the whole Julian day number DTOFFJ (default
2 440 000) and the fraction of the day TOFFT. Results print epochs back as calendar dates.

A flight still counts its own time from departure (the integrators' ``t``); the absolute
time of a point is ``epoch + t``, which is what the ephemeris kernels are evaluated at.
"""

from __future__ import annotations

import datetime as _dt
import re
import warnings

import erfa



def _erfa(name, *args):
    """An ERFA call without its "dubious year" warning: dates past the last announced leap
    second (future UTC is not yet defined) keep the last offset, which is what a planner
    expects."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", erfa.ErfaWarning)
        return getattr(erfa, name)(*args)

J2000_JD = 2451545.0  # TDB
DAY = 86400.0
SCALES = ("TDB", "TT", "UTC")
NBODY_JD = 2440000.0  # DTOFFJ's default (l. 1363)

_ISO = re.compile(r"^\s*(-?\d{4})-(\d{1,2})-(\d{1,2})(?:[T ](\d{1,2}):(\d{2})(?::(\d{2}(?:\.\d*)?))?)?\s*"
                  r"(?:(TDB|TT|UTC|Z))?\s*$", re.IGNORECASE)


class EpochError(ValueError):
    """An epoch that cannot be read; the message says what is expected."""


def _tt_minus_tdb(tt1: float, tt2: float) -> float:
    """TDB - TT (s) at a TT (or TDB: the difference is 1.7 ms either way) two-part JD."""
    return _erfa("dtdb", tt1, tt2, 0.0, 0.0, 0.0, 0.0)


def _to_tdb_jd(d1: float, d2: float, scale: str) -> tuple[float, float]:
    """A two-part JD in ``scale`` as a two-part TDB JD."""
    if scale == "TDB":
        return d1, d2
    if scale == "UTC":
        d1, d2 = _erfa("utctai", d1, d2)
        d1, d2 = _erfa("taitt", d1, d2)
    return _erfa("tttdb", d1, d2, _tt_minus_tdb(d1, d2))


def from_julian(jd_whole: float, fraction: float = 0.0, scale: str = "TDB") -> float:
    """TDB seconds past J2000 of a Julian date given as NBODY's DTOFFJ + TOFFT."""
    scale = _scale(scale)
    t1, t2 = _to_tdb_jd(float(jd_whole), float(fraction), scale)
    return ((t1 - J2000_JD) + t2) * DAY


def from_calendar(year: int, month: int, day: int, hour: int = 0, minute: int = 0, second: float = 0.0,
                  scale: str = "TDB") -> float:
    """TDB seconds past J2000 of a calendar date in ``scale`` (Gregorian)."""
    scale = _scale(scale)
    try:
        d1, d2 = _erfa("dtf2d", scale, year, month, day, hour, minute, second)
    except (erfa.ErfaError, ValueError) as exc:
        raise EpochError(f"not a valid date: {year:04d}-{month:02d}-{day:02d} {hour:02d}:{minute:02d}:{second:g} "
                         f"({exc})") from None
    t1, t2 = _to_tdb_jd(d1, d2, scale)
    return ((t1 - J2000_JD) + t2) * DAY


def parse(value, scale: str | None = None) -> float:
    """TDB seconds past J2000 of an ISO date (``2030-07-01``, ``2030-07-01T12:00:00 UTC``),
    a ``date``/``datetime`` (as YAML reads unquoted dates) in ``scale`` (TDB by default),
    or a number (already TDB seconds past J2000)."""
    if isinstance(value, bool):
        raise EpochError(f"expected an ISO date such as 2030-07-01T00:00:00, got {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, _dt.datetime):
        if value.tzinfo is not None:  # an explicit offset: the date is in UTC
            value = value.astimezone(_dt.timezone.utc).replace(tzinfo=None)
            if scale not in (None, "UTC"):
                raise EpochError(f"a date with a UTC offset is in UTC, not {scale}")
            scale = "UTC"
        return from_calendar(value.year, value.month, value.day, value.hour, value.minute,
                             value.second + value.microsecond * 1e-6, scale or "TDB")
    if isinstance(value, _dt.date):
        return from_calendar(value.year, value.month, value.day, scale=scale or "TDB")
    m = _ISO.match(str(value))
    if not m:
        raise EpochError(f"expected an ISO date such as 2030-07-01T00:00:00 (optionally followed by "
                         f"{', '.join(SCALES)}), got {value!r}")
    y, mo, d, hh, mm, ss, sc = m.groups()
    if sc is not None:
        sc = "UTC" if sc.upper() == "Z" else sc.upper()
        if scale is not None and _scale(scale) != sc:
            raise EpochError(f"the date says {sc} but the scale given is {scale}")
    return from_calendar(int(y), int(mo), int(d), int(hh or 0), int(mm or 0), float(ss or 0.0),
                         sc or scale or "TDB")


def _scale(scale: str) -> str:
    s = str(scale).upper()
    if s not in SCALES:
        raise EpochError(f"unknown time scale {scale!r} (valid: {', '.join(SCALES)})")
    return s


def julian_date(tdb_s: float, scale: str = "TDB") -> float:
    """The Julian date (one number) of a TDB-seconds epoch in ``scale``."""
    d1, d2 = _from_tdb(tdb_s, _scale(scale))
    return d1 + d2


def _from_tdb(tdb_s: float, scale: str) -> tuple[float, float]:
    d1, d2 = J2000_JD, tdb_s / DAY
    if scale == "TDB":
        return d1, d2
    d1, d2 = _erfa("tdbtt", d1, d2, _tt_minus_tdb(d1, d2))
    if scale == "TT":
        return d1, d2
    d1, d2 = _erfa("tttai", d1, d2)
    return _erfa("taiutc", d1, d2)


def iso(tdb_s: float, scale: str = "TDB", digits: int = 3) -> str:
    """A TDB-seconds epoch as an ISO date in ``scale``, e.g. ``2030-07-01T00:00:00.000 TDB``."""
    scale = _scale(scale)
    d1, d2 = _from_tdb(tdb_s, scale)
    y, mo, d, (hh, mm, ss, frac) = _erfa("d2dtf", scale, digits, d1, d2)
    tail = f".{frac:0{digits}d}" if digits > 0 else ""
    return f"{y:04d}-{mo:02d}-{d:02d}T{hh:02d}:{mm:02d}:{ss:02d}{tail} {scale}"


def from_case(raw, where) -> float:
    """The ``epoch:`` of a case: an ISO date, or a mapping ``{date, scale}`` or
    ``{julian_day, fraction, scale}`` (NBODY's DTOFFJ and TOFFT). ``where(key, message)``
    reports a bad value at its key (and raises)."""
    if isinstance(raw, dict):
        allowed = ("date", "scale", "julian_day", "fraction")
        for k in raw:
            if k not in allowed:
                where(k, f"unknown key {k!r} (allowed: {', '.join(allowed)})")
        scale = raw.get("scale", "TDB")
        if not isinstance(scale, str) or scale.upper() not in SCALES:
            where("scale", f"expected one of {', '.join(SCALES)}, got {scale!r}")
        if ("date" in raw) == ("julian_day" in raw or "fraction" in raw):
            where(None, "give date, or julian_day with fraction (NBODY's DTOFFJ, TOFFT), not both or neither")
        try:
            if "date" in raw:
                return parse(raw["date"], scale.upper())
            jd, frac = raw.get("julian_day", NBODY_JD), raw.get("fraction", 0.0)
            for k, v in (("julian_day", jd), ("fraction", frac)):
                if isinstance(v, bool) or not isinstance(v, (int, float)):
                    where(k, f"expected a number of days, got {v!r}")
            return from_julian(jd, frac, scale.upper())
        except EpochError as exc:
            where("date" if "date" in raw else "julian_day", str(exc))
    try:
        return parse(raw)
    except EpochError as exc:
        where(None, str(exc))
    raise AssertionError("where() must raise")
