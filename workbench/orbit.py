"""Osculating orbit elements from position and velocity, NBODY eqs. (119)-(125).

Returns e, omega, node, inclination, mean anomaly, semilatus rectum and true anomaly
(angles in rad), elliptic or hyperbolic; the parabolic case e = 1 returns M = nan.
"""

from __future__ import annotations

import math

import numpy as np


def elements(r, v, mu):
    r = np.asarray(r, float)
    v = np.asarray(v, float)
    h = np.cross(r, v)  # (120)
    hn = float(np.linalg.norm(h))  # (121)
    rn = float(np.linalg.norm(r))
    p = hn * hn / mu  # (119a)
    incl = math.acos(max(-1.0, min(1.0, h[2] / hn))) if hn > 0 else 0.0
    node = math.atan2(h[0], -h[1]) if math.hypot(h[0], h[1]) > 1e-12 * hn else 0.0
    evec = np.cross(v, h) / mu - r / rn
    e = float(np.linalg.norm(evec))
    # true anomaly (124) and argument of latitude
    nu = math.atan2(hn * float(np.dot(r, v)) / mu, p - rn) if e > 1e-12 else 0.0
    cn, sn = math.cos(node), math.sin(node)
    u = math.atan2(r[2] / max(math.sin(incl), 1e-300), r[0] * cn + r[1] * sn) if incl > 1e-12 else \
        math.atan2(r[1], r[0]) - node
    omega = u - nu if e > 1e-12 else 0.0
    omega = (omega + math.pi) % (2 * math.pi) - math.pi
    if e < 1.0:
        E = 2.0 * math.atan2(math.sqrt(1 - e) * math.sin(nu / 2), math.sqrt(1 + e) * math.cos(nu / 2))
        M = E - e * math.sin(E)  # (113a)
    elif e > 1.0:
        F = 2.0 * math.atanh(math.sqrt((e - 1) / (e + 1)) * math.tan(nu / 2))
        M = e * math.sinh(F) - F  # (113b), sign as a positive mean anomaly after periapsis
    else:
        M = math.nan
    return {"e": e, "omega": omega, "node": node, "incl": incl, "M": M, "p": p, "nu": nu}
