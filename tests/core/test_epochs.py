"""Epochs against pyerfa (the IAU's SOFA routines) and textbook values."""

import datetime

import erfa
import pytest

from workbench import epochs

# the reference calls below warn for dates past the last announced leap second
pytestmark = pytest.mark.filterwarnings("ignore::erfa.ErfaWarning")


def _erfa_tdb_seconds(scale, y, mo, d, h, mi, s):
    """UTC/TT -> TDB seconds past J2000 composed from the ERFA calls step by step."""
    d1, d2 = erfa.dtf2d(scale, y, mo, d, h, mi, s)
    if scale == "UTC":
        d1, d2 = erfa.taitt(*erfa.utctai(d1, d2))
    if scale in ("UTC", "TT"):
        d1, d2 = erfa.tttdb(d1, d2, erfa.dtdb(d1, d2, 0.0, 0.0, 0.0, 0.0))
    return (d1 - 2451545.0 + d2) * 86400.0


@pytest.mark.parametrize("scale", ["UTC", "TT", "TDB"])
@pytest.mark.parametrize("date", [(1968, 5, 23, 12, 0, 0.0), (2000, 1, 1, 12, 0, 0.0), (2016, 12, 31, 23, 59, 60.5),
                                  (2031, 3, 14, 6, 30, 15.25)])
def test_iso_dates_convert_as_erfa_does(scale, date):
    y, mo, d, h, mi, s = date
    if s >= 60.0 and scale != "UTC":
        pytest.skip("a leap second exists in UTC only")
    text = f"{y:04d}-{mo:02d}-{d:02d}T{h:02d}:{mi:02d}:{s:06.3f} {scale}"
    assert epochs.parse(text) == pytest.approx(_erfa_tdb_seconds(scale, y, mo, d, h, mi, s), abs=1e-6)  # 1 us


def test_textbook_offsets():
    # J2000 is 2000-01-01T12:00:00 TT, TT - UTC = 32.184 s + 32 leap seconds, TDB - TT < 2 ms
    assert epochs.parse("2000-01-01T12:00:00 TT") == pytest.approx(0.0, abs=2e-3)
    assert epochs.parse("2000-01-01T11:58:55.816 UTC") == pytest.approx(0.0, abs=2e-3)
    # TAI - UTC = 37 s since 2017 (IERS Bulletin C): TT - UTC = 69.184 s
    t_utc = epochs.parse("2030-07-01T00:00:00 UTC")
    t_tt = epochs.parse("2030-07-01T00:00:00 TT")
    assert t_utc - t_tt == pytest.approx(69.184, abs=2e-3)


def test_nbody_julian_date_and_round_trips():
    # DTOFFJ = 2440000, TOFFT = 0: JD 2440000.0 is 1968-05-23T12:00 (Meeus, Astronomical Algorithms, ch. 7)
    t = epochs.from_julian(2440000.0, 0.0, "TDB")
    assert epochs.iso(t, "TDB", 0) == "1968-05-23T12:00:00 TDB"
    assert epochs.julian_date(t) == pytest.approx(2440000.0, abs=1e-9)
    assert epochs.from_julian(2440000.0, 0.25) - t == pytest.approx(21600.0, abs=1e-6)
    for text in ("2030-07-01T00:00:00.000 UTC", "1999-12-31T23:59:59.500 TT", "2045-02-28T13:14:15.000 TDB"):
        scale = text.split()[-1]
        assert epochs.iso(epochs.parse(text), scale) == text
    # what YAML gives for unquoted dates
    assert epochs.parse(datetime.date(2030, 7, 1)) == epochs.parse("2030-07-01T00:00:00 TDB")
    assert epochs.parse(datetime.datetime(2030, 7, 1, 6)) == epochs.parse("2030-07-01T06:00:00")


def test_case_epochs_and_bad_input():
    msgs = []

    def where(key, message):
        msgs.append((key, message))
        raise ValueError(message)

    assert epochs.from_case({"julian_day": 2440000, "fraction": 0.5}, where) == pytest.approx(
        epochs.parse("1968-05-24T00:00:00"), abs=1e-6)
    assert epochs.from_case({"date": "2030-07-01", "scale": "UTC"}, where) == epochs.parse("2030-07-01 UTC")
    for bad, key in (({"date": "2030-07-01", "scale": "UT1"}, "scale"), ("July 2030", None),
                     ({"date": "2030-07-01", "julian_day": 1}, None), ({"when": 1}, "when")):
        with pytest.raises(ValueError):
            epochs.from_case(bad, where)
        assert msgs[-1][0] == key
    assert "ISO date" in msgs[1][1]
    with pytest.raises(epochs.EpochError, match="not a valid date"):
        epochs.parse("2030-02-30")
