"""Two-body utilities for scripts: Kepler's problem and orbit elements, SI in and out.

::

    from workbench import astro
    r, v = astro.kepler(3.986004418e14, r0, v0, 3600.0)       # m, m/s after one hour
    el = astro.elements(mu, r, v)                              # Elements(p, e, inc, raan, argp, nu)
    r, v = astro.state_from_elements(mu, el)                   # and back
    el.a, el.mean_anomaly, astro.period(mu, el)                # derived values
    for v1, v2 in astro.lambert(mu, r1, r2, tof, revolutions=1):  # every conic r1 -> r2
        ...
    b = astro.bplane(mu, r, v)                                 # B.T, B.R, |B|, theta, S, T, R

Every conic is handled: ellipses, the parabola and hyperbolas (``kepler`` by universal
variables, :mod:`workbench.kernels.conic`), with the singular element sets of MAESTRO's
ORBIT (CR-132910 l. 5950-6040): an equatorial orbit has ``raan = 0`` (``argp`` is then the
longitude of pericentre), a circular one ``argp = 0`` (``nu`` is the argument of latitude,
or the true longitude if also equatorial). Angles in rad, lengths in m, times in s,
``mu`` in m^3/s^2. The compiled kernels are the ones the propagation methods use.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .bplane import BPlane, bplane  # noqa: F401  (public: B-plane parameters, MAESTRO's BVE)
from .kernels import conic as _conic
from .kernels import elements as _el
from .lambert import lambert  # noqa: F401  (public: Lambert's problem, Izzo's method)


class Elements(NamedTuple):
    """Classical elements in the form valid for every conic.

    p: semilatus rectum (m); e: eccentricity; inc: inclination (rad, 0..pi); raan: right
    ascension (longitude) of the ascending node (rad); argp: argument of pericentre
    (rad); nu: true anomaly (rad; in (-pi, pi] on open conics)."""

    p: float
    e: float
    inc: float
    raan: float
    argp: float
    nu: float

    @property
    def a(self) -> float:
        """Semi-major axis (m): p/(1 - e^2), negative for a hyperbola, inf for a parabola."""
        return self.p / (1.0 - self.e ** 2) if self.e != 1.0 else math.inf

    @property
    def mean_anomaly(self) -> float:
        """M (rad): E - e sin E, e sinh F - F, or Barker's D + D^3/3 (D = tan(nu/2)) for e = 1."""
        return mean_from_true(self.e, self.nu)

    @classmethod
    def from_a(cls, a, e, inc, raan, argp, nu) -> "Elements":
        """From the semi-major axis (m; negative for a hyperbola), as MAESTRO's ELM (a, e, ...)."""
        if e == 1.0:
            raise ValueError("a parabola has no finite semi-major axis: give p")
        return cls(a * (1.0 - e * e), e, inc, raan, argp, nu)


def _vec(x, name):
    a = np.asarray(x, dtype=float)
    if a.shape != (3,):
        raise ValueError(f"{name}: expected a 3-vector, got shape {a.shape}")
    return a


def kepler(mu: float, r0, v0, dt):
    """The two-body state ``dt`` seconds after (r0, v0) on any conic, by universal variables.

    ``dt`` may be a scalar (returns two 3-vectors) or an array of times (returns arrays of
    shape ``dt.shape + (3,)``); negative times propagate backwards."""
    r0 = _vec(r0, "r0")
    v0 = _vec(v0, "v0")
    if not mu > 0:
        raise ValueError(f"mu: expected a value > 0 m^3/s^2, got {mu}")
    t = np.asarray(dt, dtype=float)
    flat = t.reshape(-1)
    out = np.empty((flat.size, 6))
    for k, tk in enumerate(flat):
        out[k] = _conic.kepler(float(mu), *r0, *v0, float(tk))
    if t.ndim == 0:
        return out[0, :3], out[0, 3:]
    return out[:, :3].reshape(t.shape + (3,)), out[:, 3:].reshape(t.shape + (3,))


def elements(mu: float, r, v) -> Elements:
    """Classical elements of the state (r, v): see :class:`Elements` and the singular cases
    of the module docstring."""
    return Elements(*_conic.to_elements(float(mu), *_vec(r, "r"), *_vec(v, "v")))


def state_from_elements(mu: float, elements) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity from an :class:`Elements` (or any (p, e, inc, raan, argp, nu))."""
    p, e, inc, raan, argp, nu = (float(x) for x in elements)
    if not p > 0:
        raise ValueError(f"p: expected a semilatus rectum > 0 m, got {p}")
    if e < 0:
        raise ValueError(f"e: expected an eccentricity >= 0, got {e}")
    if 1.0 + e * math.cos(nu) <= 0.0:
        raise ValueError(f"nu: true anomaly {nu} rad is beyond the asymptote of an e = {e} conic "
                         f"(|nu| < {math.acos(-1.0 / e) if e > 1 else math.pi} rad)")
    s = np.array(_conic.from_elements(float(mu), p, e, inc, raan, argp, nu))
    return s[:3], s[3:]


def mean_from_true(e: float, nu: float) -> float:
    """Mean anomaly (rad) from the true anomaly on any conic (MAESTRO's TRMN, l. 8746-8800)."""
    if e == 1.0:
        d = math.tan(0.5 * nu)
        return d + d ** 3 / 3.0
    if e < 1.0:
        E = 2.0 * math.atan2(math.sqrt(1.0 - e) * math.sin(0.5 * nu), math.sqrt(1.0 + e) * math.cos(0.5 * nu))
        return E - e * math.sin(E)
    F = 2.0 * math.atanh(math.sqrt((e - 1.0) / (e + 1.0)) * math.tan(0.5 * nu))
    return e * math.sinh(F) - F


def true_from_mean(e: float, M: float) -> float:
    """True anomaly (rad) from the mean anomaly on any conic: Kepler's equation by Newton
    (:func:`workbench.kernels.elements.true_anomaly`), Barker's cubic for the parabola."""
    if e == 1.0:
        w = (1.5 * M + math.sqrt(1.0 + 2.25 * M * M)) ** (1.0 / 3.0) if M >= 0 else \
            -(-1.5 * M + math.sqrt(1.0 + 2.25 * M * M)) ** (1.0 / 3.0)
        return 2.0 * math.atan(w - 1.0 / w)
    return float(_el.true_anomaly(e, M))


def period(mu: float, el: Elements) -> float:
    """Period (s) of an elliptic orbit; inf for open conics."""
    if el.e >= 1.0:
        return math.inf
    return 2.0 * math.pi * math.sqrt(el.a ** 3 / mu)


def energy(mu: float, r, v) -> float:
    """Specific orbital energy v^2/2 - mu/r (J/kg)."""
    r, v = _vec(r, "r"), _vec(v, "v")
    return 0.5 * float(v @ v) - mu / float(np.linalg.norm(r))


def angular_momentum(r, v) -> np.ndarray:
    """Specific angular momentum R x V (m^2/s)."""
    return np.cross(_vec(r, "r"), _vec(v, "v"))
