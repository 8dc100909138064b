"""Units: strings such as ``500 d`` or ``29.7847 km/s`` converted to SI at load time.

A unit expression is a product of factors separated by ``*`` or ``/`` (one ``/`` at
most, everything after it in the denominator), each factor a known symbol with an
optional integer power (``m^3/s^2``, ``kg s/m``). Dimensions are tracked as exponent
tuples (m, kg, s, rad) so a value can be checked against the quantity it is given for.
"""

from __future__ import annotations

import math
import re

# symbol: (factor to SI, (m, kg, s, rad))
_UNITS: dict[str, tuple[float, tuple[int, int, int, int]]] = {
    "1": (1.0, (0, 0, 0, 0)),
    "m": (1.0, (1, 0, 0, 0)),
    "km": (1e3, (1, 0, 0, 0)),
    "au": (1.495978730e11, (1, 0, 0, 0)),  # NBODY Table I
    "AU": (1.495978730e11, (1, 0, 0, 0)),
    "kg": (1.0, (0, 1, 0, 0)),
    "t": (1e3, (0, 1, 0, 0)),
    "s": (1.0, (0, 0, 1, 0)),
    "min": (60.0, (0, 0, 1, 0)),
    "h": (3600.0, (0, 0, 1, 0)),
    "d": (86400.0, (0, 0, 1, 0)),
    "day": (86400.0, (0, 0, 1, 0)),
    "days": (86400.0, (0, 0, 1, 0)),
    "yr": (365.25 * 86400.0, (0, 0, 1, 0)),
    "rad": (1.0, (0, 0, 0, 1)),
    "deg": (math.pi / 180.0, (0, 0, 0, 1)),
    "N": (1.0, (1, 1, -2, 0)),
    "W": (1.0, (2, 1, -3, 0)),
    "kW": (1e3, (2, 1, -3, 0)),
    "Pa": (1.0, (-1, 1, -2, 0)),
}

DIMENSIONLESS = (0, 0, 0, 0)
ANGLE = (0, 0, 0, 1)

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"
_VALUE_RE = re.compile(rf"^\s*({_NUMBER})\s*(.*?)\s*$")


class UnitError(ValueError):
    """A unit string that cannot be read, or whose dimension does not fit."""


def parse_unit(text: str) -> tuple[float, tuple[int, int, int, int]]:
    """Factor to SI and dimension of a unit expression such as ``m^3/s^2``."""
    text = text.strip()
    if not text:
        return 1.0, DIMENSIONLESS
    num, _, den = text.partition("/")
    factor = 1.0
    dim = [0, 0, 0, 0]
    for part, sign in ((num, 1), (den, -1)):
        for token in re.split(r"[\s*·]+", part.strip()):
            if not token:
                continue
            sym, _, power = token.partition("^")
            if sym not in _UNITS:
                raise UnitError(f"unknown unit {sym!r} (known: {', '.join(sorted(_UNITS))})")
            try:
                n = int(power) if power else 1
            except ValueError:
                raise UnitError(f"bad power in {token!r}") from None
            f, d = _UNITS[sym]
            factor *= f ** (sign * n)
            for i in range(4):
                dim[i] += sign * n * d[i]
    return factor, tuple(dim)


def to_si(value, unit: str) -> float:
    """Convert ``value`` given in ``unit`` to SI."""
    return float(value) * parse_unit(unit)[0]


def from_si(value: float, unit: str) -> float:
    """Express an SI value in ``unit``."""
    return float(value) / parse_unit(unit)[0]


def same_dimension(a: str, b: str) -> bool:
    return parse_unit(a)[1] == parse_unit(b)[1]


def parse_value(raw, unit: str, finite: bool = True) -> float:
    """An SI float from a case-file value for a quantity whose SI unit is ``unit``.

    A bare number is taken in ``unit`` (the quantity's own unit, e.g. deg for angles);
    a string ``"<number> <unit>"`` is converted, after checking that its dimension is
    that of ``unit`` (angles and plain numbers are interchangeable only through rad).
    Fortran-style exponents (``1.49597893D11``) are accepted.

    With ``finite`` (every quantity of a case) NaN, infinity and numbers beyond the float
    range (``1e999``, ``.inf``, or a value whose conversion to SI overflows) are refused:
    a bound check such as ``value <= 0`` is false for NaN and would let it through.
    """
    if isinstance(raw, bool):
        raise UnitError(f"expected a number, got {raw!r}")
    if isinstance(raw, (int, float)):
        try:
            value = to_si(raw, unit)
        except OverflowError:  # an integer beyond the float range
            raise UnitError(f"expected a finite number, got an integer of {len(str(abs(raw)))} digits") from None
        return _checked(value, raw, finite)
    if not isinstance(raw, str):
        raise UnitError(f"expected a number or '<number> <unit>', got {raw!r}")
    m = _VALUE_RE.match(raw)
    if not m:
        raise UnitError(f"expected a number or '<number> <unit>', got {raw!r}")
    number = float(m.group(1).replace("D", "e").replace("d", "e"))
    given = m.group(2)
    if not given:
        return _checked(to_si(number, unit), raw, finite)
    f_given, d_given = parse_unit(given)
    f_want, d_want = parse_unit(unit)
    if d_given != d_want:
        raise UnitError(f"unit {given!r} does not fit a quantity in {unit or 'no unit'!r}")
    return _checked(number * f_given, raw, finite)


def _checked(value: float, raw, finite: bool) -> float:
    if finite and not math.isfinite(value):
        raise UnitError(f"expected a finite number, got {raw!r}")
    return value


def si_unit_of(unit: str) -> str:
    """The SI unit of ``unit``'s dimension, e.g. ``m^3 s^-2`` for ``km^3/s^2``, ``1`` for none."""
    dim = parse_unit(unit)[1]
    parts = [f"{sym}^{n}" if n != 1 else sym for sym, n in zip(("m", "kg", "s", "rad"), dim) if n]
    return " ".join(parts) or "1"
