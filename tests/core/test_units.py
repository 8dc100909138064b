"""Unit strings converted to SI at load time."""

import math

import pytest

from workbench.units import UnitError, parse_value


@pytest.mark.parametrize("raw,unit,expected", [
    ("500 d", "s", 500 * 86400.0),
    ("29.7847 km/s", "m/s", 29784.7),
    ("1 au", "m", 1.495978730e11),  # NBODY Table I
    ("30 deg", "rad", math.pi / 6),
    (30, "deg", math.pi / 6),  # a bare number is in the key's own unit
    ("1.49597893D11", "m", 1.49597893e11),  # Fortran exponent, as in NBODY's input decks
    ("3.986e14 m^3/s^2", "m^3/s^2", 3.986e14),
    ("2 kg s/m", "kg s/m", 2.0),
    ("10 kW", "W", 1e4),
])
def test_parse_value(raw, unit, expected):
    assert parse_value(raw, unit) == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize("raw,unit,message", [
    ("5 km", "s", "unit 'km' does not fit a quantity in 's'"),
    ("5 furlong", "m", "unknown unit 'furlong'"),
    ("fast", "s", "expected a number or '<number> <unit>', got 'fast'"),
    (True, "s", "expected a number, got True"),
])
def test_bad_values(raw, unit, message):
    with pytest.raises(UnitError) as exc:
        parse_value(raw, unit)
    assert message in str(exc.value)
