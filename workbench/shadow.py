"""Shadows of a body on a spacecraft: the conical umbra and penumbra (MAESTRO's SHADOW and
SHORB2, CR-132910 l. 7560-7810, inventory 5.1).

The Sun (radius R_s, at distance d in direction u-hat from the body's centre) and the body
(radius R) define two cones about the anti-Sun axis -u-hat:

* the umbra converges behind the body with half-angle alpha_u, sin(alpha_u) = (R_s - R) / d,
  apex at R / sin(alpha_u) behind the centre;
* the penumbra diverges from an apex R / sin(alpha_p) on the Sun's side, sin(alpha_p) =
  (R_s + R) / d.

With x = -r . u-hat the distance behind the centre along the axis and y the distance from
the axis, a cone's surface is y cos(alpha) + s x sin(alpha) = R (s = +1 umbra, -1 penumbra),
so the signed distance of a point outside the cone is

    D = y cos(alpha) + s x sin(alpha) - R        (negative inside; SHADOW's "distance to cone")

A cone touches the body along the circle x = s R sin(alpha): only points beyond it can be
in that cone's shadow (short of it D is r - R; :func:`workbench.kernels.cones.cone_distance`,
the compiled function the solar-pressure force's umbra events use too).

which is smooth along a trajectory and serves as an event function. :func:`region` names
the region of a point, :func:`sunlit_fraction` gives the visible fraction of the solar disk
(the two disks' overlap, Montenbruck and Gill, *Satellite Orbits*, 2000, sect. 3.4.2).

On a fixed conic (SHORB2), r = p / (1 + e cos nu): with the Sun at elevation delta above the
orbit plane and its projection at true anomaly gamma, theta = nu - gamma and
X = cos(theta), the cone condition squared twice is a quartic in X (the same reduction as
SHORB2's, l. 7769-7787, derived here afresh in these variables):

    L = p^2 cos^2(alpha) (1 - cos^2(delta) X^2),
    K = R (1 + e cos(gamma) X) - s p cos(delta) sin(alpha) X,   M = -R e sin(gamma),
    (L - K^2 - M^2 (1 - X^2))^2 = 4 K^2 M^2 (1 - X^2).

Its real roots in [-1, 1] give candidate anomalies theta = +-acos(X); those that satisfy the
cone equation before squaring, on the cone's own nappe, are the crossings, each classed as
entry or exit by the sign of dD/dnu. :func:`orbit_shadow` returns them.

SI: m, rad.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .kernels.cones import cone_distance

R_SUN = 6.957e8  # m, IAU 2015 nominal solar radius

SUNLIT, PENUMBRA, UMBRA = "sunlit", "penumbra", "umbra"


def cone_distances(r, r_sun, radius: float, sun_radius: float = R_SUN) -> tuple[float, float]:
    """(D_umbra, D_penumbra), m: the signed distances of the point ``r`` (body-centred) from the
    two cones, negative inside. ``r_sun``: the Sun's position from the body's centre."""
    r = np.asarray(r, dtype=float)
    r_sun = np.asarray(r_sun, dtype=float)
    d = float(np.linalg.norm(r_sun))
    u = -r_sun / d
    args = (float(r[0]), float(r[1]), float(r[2]), float(u[0]), float(u[1]), float(u[2]), radius)
    return (cone_distance(*args, (sun_radius - radius) / d, 1.0),
            cone_distance(*args, (sun_radius + radius) / d, -1.0))


def region(r, r_sun, radius: float, sun_radius: float = R_SUN) -> str:
    """``"umbra"``, ``"penumbra"`` or ``"sunlit"`` for the point ``r`` (outside the body)."""
    du, dp = cone_distances(r, r_sun, radius, sun_radius)
    if du < 0.0:
        return UMBRA
    return PENUMBRA if dp < 0.0 else SUNLIT


def sunlit_fraction(r, r_sun, radius: float, sun_radius: float = R_SUN) -> float:
    """The fraction of the solar disk seen from ``r``: 1 in sunlight, 0 in umbra, the area of
    the Sun's apparent disk not covered by the body's in between."""
    r = np.asarray(r, dtype=float)
    to_sun = np.asarray(r_sun, dtype=float) - r
    a = math.asin(min(1.0, sun_radius / float(np.linalg.norm(to_sun))))  # apparent radii
    b = math.asin(min(1.0, radius / float(np.linalg.norm(r))))
    c = math.acos(max(-1.0, min(1.0, float(-r @ to_sun) / (np.linalg.norm(r) * np.linalg.norm(to_sun)))))
    if c >= a + b:
        return 1.0
    if c <= b - a:
        return 0.0
    if c <= a - b:  # annular: the body's disk inside the Sun's
        return 1.0 - (b * b) / (a * a)
    x = (c * c + a * a - b * b) / (2.0 * c)
    y = math.sqrt(max(a * a - x * x, 0.0))
    area = a * a * math.acos(x / a) + b * b * math.acos((c - x) / b) - c * y
    return 1.0 - area / (math.pi * a * a)


class Crossing(NamedTuple):
    true_anomaly: float  # rad, in (-pi, pi]
    kind: str  # "umbra" or "penumbra"
    entry: bool  # True entering the cone, False leaving it


def orbit_shadow(p: float, e: float, P, Q, r_sun, radius: float, sun_radius: float = R_SUN) -> list[Crossing]:
    """The crossings of the umbra and penumbra on the conic r = p / (1 + e cos nu) with
    pericentre direction ``P`` and ``Q`` ninety degrees ahead (unit vectors), the Sun fixed at
    ``r_sun`` (SHORB2), sorted by true anomaly. An empty list: the orbit never enters the
    shadow (or stays in it: check :func:`region` at any point)."""
    P = np.asarray(P, dtype=float)
    Q = np.asarray(Q, dtype=float)
    W = np.cross(P, Q)
    r_sun = np.asarray(r_sun, dtype=float)
    d = float(np.linalg.norm(r_sun))
    u = r_sun / d
    # the cone axis is -u: the Sun's elevation delta above the plane and the true anomaly
    # gamma of the anti-Sun direction's projection
    delta = math.asin(max(-1.0, min(1.0, float(-u @ W))))
    gamma = math.atan2(float(-u @ Q), float(-u @ P))
    cd, cg, sg = math.cos(delta), math.cos(gamma), math.sin(gamma)
    out = []
    for kind, s, sa in ((UMBRA, 1.0, (sun_radius - radius) / d), (PENUMBRA, -1.0, (sun_radius + radius) / d)):
        ca = math.sqrt(1.0 - sa * sa)
        # L = l0 + l2 X^2; K = k0 + k1 X; M constant
        l0, l2 = p * p * ca * ca, -p * p * ca * ca * cd * cd
        k0, k1 = radius, radius * e * cg - s * p * cd * sa
        m = -radius * e * sg
        # F = L - K^2 - M^2 (1 - X^2) = f0 + f1 X + f2 X^2
        f0, f1, f2 = l0 - k0 * k0 - m * m, -2.0 * k0 * k1, l2 - k1 * k1 + m * m
        # F^2 - 4 K^2 M^2 (1 - X^2) = 0
        quartic = np.polynomial.polynomial.polymul([f0, f1, f2], [f0, f1, f2])
        quartic = np.polynomial.polynomial.polysub(
            quartic, 4.0 * m * m * np.polynomial.polynomial.polymul(np.polynomial.polynomial.polymul([k0, k1], [k0, k1]),
                                                                    [1.0, 0.0, -1.0]))
        roots = np.roots(quartic[::-1]) if np.any(quartic) else np.array([])
        seen: list[float] = []
        for root in roots:
            if abs(root.imag) > 1e-7 or abs(root.real) > 1.0 + 1e-9:
                continue
            X = max(-1.0, min(1.0, root.real))
            for theta in (math.acos(X), -math.acos(X)):
                nu = math.remainder(theta + gamma, 2.0 * math.pi)
                if 1.0 + e * math.cos(nu) <= 0.0:
                    continue  # beyond a hyperbola's asymptotes
                nu = _polish(p, e, P, Q, u, radius, nu, s, sa)
                if any(abs(math.remainder(nu - v, 2.0 * math.pi)) < 1e-7 for v in seen):
                    continue  # a double root (e = 0 squares F), found twice
                g, valid = _signed_distance(p, e, P, Q, u, radius, nu, s, sa)
                if not valid or abs(g) > 1e-6 * radius:  # a root of the squared equations only
                    continue
                slope = (_signed_distance(p, e, P, Q, u, radius, nu + 1e-7, s, sa)[0]
                         - _signed_distance(p, e, P, Q, u, radius, nu - 1e-7, s, sa)[0])
                if slope == 0.0:
                    continue  # grazing
                seen.append(nu)
                out.append(Crossing(nu, kind, slope < 0.0))
    return sorted(out, key=lambda c: c.true_anomaly)


def _polish(p, e, P, Q, u, radius, nu, s, sa) -> float:
    """The root of the unsquared D(nu) near ``nu`` by the secant method: the roots of the
    quartic lose digits where it has a double root (a circular orbit, or the Sun's projection
    on the line of apsides: the second squaring is then of a zero)."""
    h = 1e-6
    a, b = nu - h, nu + h
    fa = _signed_distance(p, e, P, Q, u, radius, a, s, sa)[0]
    fb = _signed_distance(p, e, P, Q, u, radius, b, s, sa)[0]
    for _ in range(30):
        if fb == fa:
            break
        c = b - fb * (b - a) / (fb - fa)
        a, fa = b, fb
        b = c
        fb = _signed_distance(p, e, P, Q, u, radius, b, s, sa)[0]
        if abs(b - a) < 1e-15:
            break
    return math.remainder(b, 2.0 * math.pi) if abs(b - nu) < 1e-3 else nu


def _signed_distance(p, e, P, Q, u, radius, nu, s, sa) -> tuple[float, bool]:
    """D of the module text at true anomaly ``nu`` for one cone, and whether the point lies
    where the cone itself is the boundary (past the circle of contact, short of the umbra's
    apex: the squared equations also hold on the cone's continuation and its other nappe)."""
    r = p / (1.0 + e * math.cos(nu)) * (math.cos(nu) * P + math.sin(nu) * Q)
    x = -float(r @ u)
    d = cone_distance(float(r[0]), float(r[1]), float(r[2]), float(-u[0]), float(-u[1]), float(-u[2]), radius,
                      sa, s)
    return d, not (x <= s * radius * sa or (s > 0.0 and x > radius / sa))


# -- per-orbit arcs (SHORB2 on the osculating conic), QUIKIE, days with shadows ---------------

class Arc(NamedTuple):
    kind: str  # "umbra" or "penumbra"
    entry: float  # s
    exit: float  # s


def perifocal(el) -> tuple[np.ndarray, np.ndarray]:
    """(P, Q): the unit vectors to the pericentre and ninety degrees ahead of it, of the
    elements ``el`` (:class:`workbench.astro.Elements`)."""
    cO, sO, ci, si = math.cos(el.raan), math.sin(el.raan), math.cos(el.inc), math.sin(el.inc)
    cw, sw = math.cos(el.argp), math.sin(el.argp)
    P = np.array([cO * cw - sO * sw * ci, sO * cw + cO * sw * ci, sw * si])
    Q = np.array([-cO * sw - sO * cw * ci, -sO * sw + cO * cw * ci, cw * si])
    return P, Q


def conic_arcs(mu: float, r, v, r_sun, radius: float, sun_radius: float = R_SUN) -> list[Arc]:
    """The umbra and penumbra arcs of the next revolution of the osculating ellipse of
    (r, v), the Sun fixed at ``r_sun`` (body-centred): SHORB2 (:func:`orbit_shadow`) with
    its true anomalies turned into times (s) from the state by Kepler's equation. Each arc
    begins at an entry within one period; its exit may lie beyond that period."""
    from .astro import elements, mean_from_true

    el = elements(mu, r, v)
    if not el.e < 1.0:
        raise ValueError(f"the orbit is not an ellipse (e = {el.e:.6g}): no revolution to look for shadows in")
    P, Q = perifocal(el)
    n = math.sqrt(mu / el.a ** 3)
    m0 = mean_from_true(el.e, el.nu)

    def after(nu: float, m_from: float) -> float:
        return ((mean_from_true(el.e, nu) - m_from) % (2.0 * math.pi)) / n

    crossings = orbit_shadow(el.p, el.e, P, Q, r_sun, radius, sun_radius)
    out = []
    for kind in (UMBRA, PENUMBRA):
        mine = [c for c in crossings if c.kind == kind]
        entries = [c for c in mine if c.entry]
        exits = [c for c in mine if not c.entry]
        if not entries and not exits:
            continue
        for c in entries:
            t_in = after(c.true_anomaly, m0)
            m_in = mean_from_true(el.e, c.true_anomaly)
            t_out = t_in + min(after(x.true_anomaly, m_in) for x in exits) if exits else math.inf
            out.append(Arc(kind, t_in, t_out))
    return sorted(out, key=lambda a: a.entry)


def quikie(a: float, inc: float, gamma: float, gamma_rate: float, radius: float, sun_distance: float,
           sun_radius: float = R_SUN) -> tuple[float | None, float | None, bool]:
    """MAESTRO's QUIKIE (CR-132910 l. 6911-6984): the shadow season of a circular orbit of
    radius ``a`` and inclination ``inc`` to the plane of the Sun's apparent path, with
    gamma = Psi - Omega the Sun's longitude from the ascending node, changing at
    ``gamma_rate`` (rad/s: the Sun's rate less the node's).

    At radius a the umbra's edge is delta_c = asin(R/a) - alpha from the axis (alpha its
    half-angle: exact for the cone); the orbit crosses the umbra when the Sun's elevation
    above the orbit plane is within delta_c, |sin(i) sin(gamma)| <= sin(delta_c), that is
    for gamma within gamma_c = asin(sin(delta_c) / sin(i)) of 0 or pi. Returns (TF1, TF2,
    in shadow season): TF1 the time (s) to the next season, or minus the time to its end
    when in it; TF2 = (pi - 2 gamma_c) / |gamma_rate| the shadow-free time. A low
    inclination (sin(delta_c) >= sin(i): some shadow every orbit) gives (None, None, True),
    the manual's 999.9."""
    alpha = math.asin((sun_radius - radius) / sun_distance)
    delta_c = math.asin(min(1.0, radius / a)) - alpha
    si = abs(math.sin(inc))
    if math.sin(delta_c) >= si:
        return None, None, True
    gamma_c = math.asin(math.sin(delta_c) / si)
    rate = abs(gamma_rate)
    if rate == 0.0:
        raise ValueError("quikie: the Sun does not move against the node (gamma_rate = 0)")
    g = (gamma if gamma_rate > 0 else -gamma) % math.pi  # the seasons are symmetric about 0 and pi
    tf2 = (math.pi - 2.0 * gamma_c) / rate
    if g <= gamma_c:
        return -(gamma_c - g) / rate, tf2, True
    if g >= math.pi - gamma_c:
        return -(math.pi + gamma_c - g) / rate, tf2, True
    return (math.pi - gamma_c - g) / rate, tf2, False


def node_rate(mu: float, a: float, inc: float, radius: float, j2: float, tidal: float = 0.0) -> float:
    """QUIKIE's node rate (rad/s) of a circular orbit: the body's J2 and a distant third
    body (``tidal`` = mu_3 / d_3^3, s^-2), -1.5 n J2 (R/a)^2 cos i - 0.75 tidal / n cos i
    (the manual prints both with + and the signed C2; the physical rates are regressions
    for a prograde orbit, e.g. Vallado eq. 9-41 for the first)."""
    n = math.sqrt(mu / a ** 3)
    return -1.5 * n * j2 * (radius / a) ** 2 * math.cos(inc) - 0.75 * tidal / n * math.cos(inc)


def by_day(arcs, epoch: float, scale: str = "UTC") -> list[dict]:
    """The days with shadows (SADOUT's calendar): for each calendar day (in ``scale``) that
    has an arc entering on it, per kind the number of arcs, their total and longest
    duration (s). ``arcs``: (kind, entry, exit) with times in s from ``epoch`` (TDB s past
    J2000)."""
    from . import epochs

    days: dict[str, dict] = {}
    for kind, t_in, t_out in arcs:
        date = epochs.iso(epoch + t_in, scale)[:10]
        d = days.setdefault(date, {}).setdefault(kind, {"arcs": 0, "total": 0.0, "longest": 0.0})
        d["arcs"] += 1
        d["total"] += t_out - t_in
        d["longest"] = max(d["longest"], t_out - t_in)
    return [{"date": k, **v} for k, v in sorted(days.items())]
