"""B-plane targeting parameters of a state relative to a target body (MAESTRO's BVE).

::

    from workbench.bplane import bplane
    b = bplane(mu_moon, r, v)              # r, v relative to the target, m and m/s
    b.b_t, b.b_r, b.b_mag, b.theta         # m, m, m, rad

The B-plane is normal to the asymptote S of the approach hyperbola and holds the target's
centre; B is the vector from the centre to the point where the asymptote pierces it.
T = (S x k) / |S x k| with k the pole of the frame of r and v (the z axis: the Earth's
equator for an equatorial frame, the ecliptic for an ecliptic one) and R = S x T. On a
hyperbola |B| = b = |a| sqrt(e^2 - 1), the semi-minor axis, and the periapsis radius is
r_p = b sqrt((e - 1) / (e + 1)).

The construction is BVE's (CR-132910 l. 2613-2778, inventory 5.4): with P the periapsis
direction, Q ninety degrees ahead in the plane of motion and cos(alpha) = 1/e,

* approach (before periapsis, the default): S = P cos(alpha) + Q sin(alpha),
  B-hat = P sin(alpha) - Q cos(alpha);
* departure (after periapsis): S = Q sin(alpha) - P cos(alpha),
  B-hat = P sin(alpha) + Q cos(alpha);
* an ellipse has no asymptote: as in BVE, S = P and B = p Q (p the semi-latus rectum), the
  pseudo B-plane through the centre normal to the line of apsides.

SI in and out.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np


class BPlane(NamedTuple):
    """B-plane parameters; vectors in the frame of the input state."""

    b_t: float  # B.T, m
    b_r: float  # B.R, m
    b_mag: float  # |B|, m (the semi-minor axis b on a hyperbola)
    theta: float  # angle of B from T toward R, rad: atan2(B.R, B.T)
    b: np.ndarray  # the B vector, m
    s: np.ndarray  # unit asymptote S (the direction of motion at infinity on approach)
    t: np.ndarray  # unit T
    r: np.ndarray  # unit R
    c3: float  # twice the energy, v^2 - 2 mu / r, m^2/s^2 (v-infinity squared on a hyperbola)
    eccentricity: float
    periapsis: float  # periapsis radius, m
    hyperbolic: bool


def bplane(mu: float, r, v, departure: bool | None = None, pole=(0.0, 0.0, 1.0)) -> BPlane:
    """The B-plane parameters of the state (``r``, ``v``) about a body of gravitational
    parameter ``mu``. ``departure`` selects the outgoing asymptote; by default the one
    of the leg the state is on (approach before periapsis, departure after it, as BVE's
    sign of sin(theta)). ``pole`` is the reference direction k of T = S x k.

    Raises ValueError for rectilinear motion (no plane) or S along the pole (T undefined)."""
    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    k = np.asarray(pole, dtype=float)
    rn = float(np.linalg.norm(r))
    h = np.cross(r, v)
    hn = float(np.linalg.norm(h))
    if hn <= 1e-12 * rn * float(np.linalg.norm(v)):
        raise ValueError("bplane: the motion is rectilinear (r parallel to v): no plane of motion")
    p = hn * hn / mu  # semi-latus rectum
    c3 = float(v @ v) - 2.0 * mu / rn
    e = math.sqrt(max(0.0, 1.0 + c3 * p / mu))
    rdot = float(r @ v) / rn
    ux = r / rn
    uw = h / hn
    uy = np.cross(uw, ux)
    if e > 1e-12:  # true anomaly theta of the state: the periapsis direction P from it
        cos_nu = (p - rn) / (e * rn)
        sin_nu = rdot * math.sqrt(p / mu) / e
        nu = math.atan2(sin_nu, cos_nu)
    else:
        nu = 0.0  # circular: the state is taken as the periapsis
    P = ux * math.cos(nu) - uy * math.sin(nu)
    Q = ux * math.sin(nu) + uy * math.cos(nu)
    rp = p / (1.0 + e)
    hyperbolic = e > 1.0
    if hyperbolic:
        ca = 1.0 / e
        sa = math.sqrt(1.0 - ca * ca)
        leaving = (math.sin(nu) > 0.0) if departure is None else departure
        if leaving:
            S, ub = Q * sa - P * ca, Q * ca + P * sa
        else:
            S, ub = Q * sa + P * ca, P * sa - Q * ca
        b_vec = ub * (mu / c3 + rp) * sa
    else:
        S, b_vec = P, Q * p
    sk = np.cross(S, k)
    skn = float(np.linalg.norm(sk))
    if skn < 1e-12:
        raise ValueError("bplane: the asymptote is along the reference pole, so T = S x k is not defined; "
                         "give another pole")
    T = sk / skn
    R = np.cross(S, T)
    bt, br = float(b_vec @ T), float(b_vec @ R)
    return BPlane(bt, br, float(np.linalg.norm(b_vec)), math.atan2(br, bt), b_vec, S, T, R, c3, e, rp, hyperbolic)
