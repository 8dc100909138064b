"""The signed distance of a point from a shadow cone of the Sun behind a spherical body
(MAESTRO's SHADOW "distance to cone", CR-132910 l. 7594-7617; inventory 5.1), shared by the
solar-pressure force's umbra events and :mod:`workbench.shadow`.

With u-hat the anti-Sun axis through the body's centre, x = r . u-hat the distance behind the
centre and rho the distance from the axis, a cone of half-angle alpha tangent to the body of
radius R_b has the surface rho cos(alpha) + s x sin(alpha) = R_b (s = +1 the umbra, which
converges behind the body, sin(alpha) = (R_s - R_b) / d; s = -1 the penumbra, which
diverges, sin(alpha) = (R_s + R_b) / d). It touches the body along the circle
x = s R_b sin(alpha); short of that circle a point is outside the cone, and there the
distance is r - R_b (same sign on the circle, so the function is continuous and an event
can locate its zero). Beyond the umbra's apex the expression stays positive: no umbra.
"""

import math

from .jit import njit  # deferred: compiled when the first flight needs it


@njit(cache=True, error_model="numpy")
def cone_distance(rx, ry, rz, ux, uy, uz, rb, sin_a, s):
    """The signed distance (m, negative inside) of the point r from the cone about the unit
    anti-Sun axis u of the body of radius ``rb``; ``sin_a`` its half-angle's sine, ``s`` +1
    for the umbra, -1 for the penumbra."""
    x = rx * ux + ry * uy + rz * uz
    if x <= s * rb * sin_a:
        return math.sqrt(rx * rx + ry * ry + rz * rz) - rb
    px, py, pz = rx - x * ux, ry - x * uy, rz - x * uz
    return math.sqrt(px * px + py * py + pz * pz) * math.sqrt(1.0 - sin_a * sin_a) + s * x * sin_a - rb
