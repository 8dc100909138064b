"""MAESTRO's gravity fields (OBSET, CR-132910 l. 6154-6256) and a user field from a file.

Unnormalized coefficients C_nm, S_nm of FIELD2's potential (l. 3467; J_n = -C_n0,
ZONL(i) = -C_i0, l. 6178), as printed:

* ``lunar-l1``: the Houston L1 lunar field, 3 x 3;
* ``jpl-15x8``: JPL's 15 x 8 lunar field (tesserals to order 8 for n <= 8, zonals to 15);
* ``mars-1971``: Mars after Mariner 1971, 4 x 3.

Reference radius and GM are Table I's (l. 2413-2456): the Moon 1738.09 km and
4902.778 km^3/s^2, Mars 3400.53 km and 42915.515 km^3/s^2 (the manual does not print a
separate reference radius for the fields).

A user field (OBSET model 5 with the 2000-series cards) is a text file of lines
``n m C S`` (``#`` comments), up to degree and order 16.

:func:`legendre_spnm` is SPNM's recursion (l. 7990-7994) with the printed ``(2m - 1)``
corrected to ``(2n - 1)`` (inventory sec. 3.4): the tests check it against the solid
harmonics of :mod:`workbench.kernels.harmonics` and show that the printed form fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MAX_DEGREE = 16  # ZONL(16), TSRL(16, 17) (l. 3446)


@dataclass(frozen=True)
class Field:
    name: str
    body: str  # whose body-fixed frame the coefficients refer to
    gm: float  # m^3/s^2
    radius: float  # m
    C: np.ndarray  # (N+1, N+1), C[n, m]
    S: np.ndarray

    @property
    def degree(self) -> int:
        return self.C.shape[0] - 1

    def truncated(self, degree: int | None = None, order: int | None = None) -> "Field":
        """NMOD/MMOD (INPUT 1094-1095): the zonals to ``degree``, the tesserals to ``order``."""
        n = self.degree if degree is None else min(degree, self.degree)
        m = n if order is None else order
        C = self.C[: n + 1, : n + 1].copy()
        S = self.S[: n + 1, : n + 1].copy()
        C[:, m + 1:] = 0.0
        S[:, m + 1:] = 0.0
        return Field(self.name, self.body, self.gm, self.radius, C, S)

    def packed(self) -> list[float]:
        """C row-major, then S: the layout of :mod:`workbench.kernels.harmonics`."""
        return [float(x) for x in self.C.ravel()] + [float(x) for x in self.S.ravel()]


def _table(rows: dict[int, list[float]], n: int) -> np.ndarray:
    a = np.zeros((n + 1, n + 1))
    for deg, vals in rows.items():
        a[deg, : len(vals)] = vals
    return a


MOON_GM, MOON_RADIUS = 4902.778e9, 1738.09e3
MARS_GM, MARS_RADIUS = 42915.515e9, 3400.53e3

_L1_C = {2: [-0.2071e-03, 0.0, 0.2072e-04], 3: [0.2100e-04, 0.3400e-04, 0.0, 0.2583e-05]}
_JPL_C = {
    2: [-0.1996e-03, 0.8171e-05, 0.2359e-04],
    3: [-0.5878e-05, 0.3001e-04, 0.4698e-05, 0.4847e-05],
    4: [0.1195e-04, -0.2226e-05, -0.2418e-05, 0.2305e-06, -0.4547e-06],
    5: [-0.4544e-05, -0.2455e-05, 0.8880e-06, -0.7774e-06, 0.1027e-06, -0.3044e-08],
    6: [0.1088e-05, -0.6373e-05, -0.6917e-06, -0.2041e-06, 0.4620e-07, -0.7564e-08, -0.7277e-08],
    7: [0.1779e-04, 0.1324e-05, -0.1293e-06, -0.1805e-06, -0.3523e-08, 0.6061e-08, -0.2837e-09, 0.2454e-10],
    8: [-0.5967e-05, -0.8040e-05, 0.2650e-06, -0.6771e-07, 0.1925e-07, 0.4844e-09, 0.1252e-08, -0.4523e-10,
        -0.3178e-11],
    9: [-0.3206e-05], 10: [0.1367e-05], 11: [-0.7311e-05], 12: [0.1251e-04], 13: [-0.3315e-04],
    14: [0.1044e-04], 15: [-0.2977e-04],
}
_JPL_S = {
    2: [0.0, -0.7213e-05, 0.4538e-05],
    3: [0.0, 0.1421e-05, 0.5748e-06, -0.2919e-05],
    4: [0.0, 0.3299e-05, -0.2389e-05, -0.5222e-06, 0.4248e-06],
    5: [0.0, -0.6925e-05, -0.3178e-06, 0.1159e-05, 0.6296e-07, -0.3012e-07],
    6: [0.0, 0.5342e-05, -0.1157e-05, -0.3484e-06, -0.9870e-07, -0.1654e-07, 0.2373e-08],
    7: [0.0, -0.1579e-05, 0.1152e-06, 0.2440e-06, 0.1295e-07, 0.5582e-08, 0.1227e-08, -0.8131e-10],
    8: [0.0, 0.6208e-05, -0.1767e-06, -0.1437e-06, -0.1757e-07, 0.2391e-08, -0.2390e-09, -0.5813e-10, 0.7798e-11],
}
_MARS_C = {2: [-0.1960e-02, 0.0, -0.5400e-04], 3: [-0.3050e-04, 0.2770e-05, 0.0, 0.0], 4: [-0.3140e-04, 0.0, 0.0, 0.0]}
_MARS_S = {2: [0.0, 0.0, 0.2900e-04], 3: [0.0, 0.2500e-04, 0.0, 0.0]}

FIELDS = {
    "lunar-l1": Field("lunar-l1", "moon", MOON_GM, MOON_RADIUS, _table(_L1_C, 3), _table({}, 3)),
    "jpl-15x8": Field("jpl-15x8", "moon", MOON_GM, MOON_RADIUS, _table(_JPL_C, 15), _table(_JPL_S, 15)),
    "mars-1971": Field("mars-1971", "mars", MARS_GM, MARS_RADIUS, _table(_MARS_C, 4), _table(_MARS_S, 4)),
}


class FieldFileError(ValueError):
    """A user field file that cannot be read; the message names the file and line."""


def read_field(path, body: str = "moon", gm: float = MOON_GM, radius: float = MOON_RADIUS) -> Field:
    """A user field from lines ``n m C S`` (degree n <= 16, 0 <= m <= n)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise FieldFileError(f"{path}: cannot read the field file: {exc.strerror}") from None
    rows = []
    for k, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.replace("D", "E").replace("d", "e").split()
        try:
            n, m, c, s = int(parts[0]), int(parts[1]), float(parts[2]), float(parts[3])
        except (ValueError, IndexError):
            raise FieldFileError(f"{path}:{k}: expected 'n m C S' (two integers, two numbers), got {line!r}") from None
        if not (1 <= n <= MAX_DEGREE and 0 <= m <= n):
            raise FieldFileError(f"{path}:{k}: degree and order must satisfy 1 <= n <= {MAX_DEGREE}, 0 <= m <= n; "
                                 f"got n = {n}, m = {m}")
        if not (math.isfinite(c) and math.isfinite(s)):
            raise FieldFileError(f"{path}:{k}: coefficients must be finite")
        rows.append((n, m, c, s))
    if not rows:
        raise FieldFileError(f"{path}: no coefficients (lines 'n m C S')")
    N = max(r[0] for r in rows)
    C = np.zeros((N + 1, N + 1))
    S = np.zeros((N + 1, N + 1))
    for n, m, c, s in rows:
        C[n, m], S[n, m] = c, s
    return Field(path.name, body, gm, radius, C, S)


def legendre_spnm(x: float, nmax: int, printed: bool = False) -> np.ndarray:
    """P[n, m] = P_n^m(x) by SPNM (l. 7990-7994): the printed starting values, the zonal
    recursion n P_n = (2n - 1) x P_{n-1} - (n - 1) P_{n-2} and, for m >= 1,
    P_n^m = P_{n-2}^m + (2n - 1) sqrt(1 - x^2) P_{n-1}^{m-1} (``printed=True``: the
    manual's (2m - 1), which is wrong)."""
    P = np.zeros((nmax + 1, nmax + 1))
    c = math.sqrt(1.0 - x * x)
    P[0, 0] = 1.0
    if nmax >= 1:
        P[1, 0], P[1, 1] = x, c
    for n in range(2, nmax + 1):
        P[n, 0] = ((2 * n - 1) * x * P[n - 1, 0] - (n - 1) * P[n - 2, 0]) / n
        for m in range(1, n + 1):
            k = (2 * m - 1) if printed else (2 * n - 1)
            P[n, m] = (P[n - 2, m] if m <= n - 2 else 0.0) + k * c * P[n - 1, m - 1]
    return P
