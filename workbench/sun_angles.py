"""Attitude angles to the Sun: MAESTRO's spin-axis-Sun angle and SUNMIN (CR-132910 POST
l. 6623-6645, SUNMIN l. 8006-8047; inventory 2.3).

* :func:`angle` is the angle between two directions (rad, in [0, pi]);
* :func:`sun_min` is SUNMIN(X, Y, Z): the least angle between the direction Z (the Sun) and
  the spin axis while it turns from X to Y along the great circle (the shorter arc, the
  reorientation). In the frame with x along X, z along R = X x Y / |X x Y| and y = R x X,
  if Z's longitude lies between 0 and Y's the least angle is Z's angle to the plane,
  asin(|R . Z| / |Z|) (printed without the absolute value: the angle to a plane is not
  signed); otherwise it is the smaller of the angles from Z to X and to Y.

Directions need not be unit vectors. SI: rad.
"""

from __future__ import annotations

import math

import numpy as np


def angle(a, b) -> float:
    """The angle between ``a`` and ``b`` (rad), by atan2 of |a x b| and a . b (exact near 0 and pi)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return math.atan2(float(np.linalg.norm(np.cross(a, b))), float(a @ b))


def sun_min(x, y, z) -> float:
    """SUNMIN: the least angle (rad) between ``z`` and the great-circle arc from ``x`` to ``y``."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    n = np.cross(x, y)
    nn = float(np.linalg.norm(n))
    if nn == 0.0:  # no turn (or half a turn, whose arc is not defined): the ends
        return min(angle(z, x), angle(z, y))
    r = n / nn
    ex = x / np.linalg.norm(x)
    ey = np.cross(r, ex)
    lon_y = math.atan2(float(y @ ey), float(y @ ex))  # in (0, pi): the shorter arc
    lon_z = math.atan2(float(z @ ey), float(z @ ex))
    if 0.0 <= lon_z <= lon_y:
        return math.asin(min(1.0, abs(float(r @ z)) / float(np.linalg.norm(z))))
    return min(angle(z, x), angle(z, y))
