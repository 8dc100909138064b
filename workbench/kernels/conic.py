"""Two-body (conic) motion for every conic type, compiled: the universal-variable Kepler
solution and the classical elements both ways with their singular cases.

Universal variables (Bate, Mueller and White, *Fundamentals of Astrodynamics*, 1971,
sec. 4.3-4.5; Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
Algorithm 8): with alpha = 2/r0 - v0^2/mu (1/a; 0 for a parabola), z = alpha chi^2 and
the Stumpff functions C(z), S(z), the universal anomaly chi solves

    sqrt(mu) dt = sigma0 chi^2 C + (1 - alpha r0) chi^3 S + r0 chi,   sigma0 = r0.v0/sqrt(mu)   (BMW 4.4-14)

and the Lagrange coefficients give the state (BMW 4.4-31..36):
f = 1 - chi^2 C/r0, g = dt - chi^3 S/sqrt(mu), fdot = sqrt(mu) chi (z S - 1)/(r r0),
gdot = 1 - chi^2 C/r. The equation is solved by the Laguerre-Conway iteration (Conway,
Celestial Mechanics 39, 1986), which converges from a rough start on every conic; an
ellipse's time is first reduced modulo its period.

Elements (MAESTRO's ORBIT, CR-132910 l. 5950-6040, in the semilatus-rectum form that
also holds for a parabola): p, e, i, Omega, omega, nu (m, rad). Singular cases, as
MAESTRO's ORBIT: an equatorial orbit (sin i < ``EQUATORIAL``) has Omega = 0 (the node
direction is the x axis, omega is then the longitude of pericentre); a circular orbit
(e < ``CIRCULAR``) has omega = 0 and nu = the argument of latitude (the true longitude if
also equatorial). The state from elements is the same expression for every case, so the
round trip holds through them.
"""

import math

from .jit import njit  # deferred: compiled when the first flight needs it

TWO_PI = 2.0 * math.pi
CIRCULAR = 1e-11  # e below which omega is undefined (set 0)
EQUATORIAL = 1e-11  # sin i below which Omega is undefined (set 0)


@njit(cache=True, error_model="numpy")
def stumpff(z):
    """C(z) = (1 - cos sqrt z)/z and S(z) = (sqrt z - sin sqrt z)/sqrt(z)^3 (BMW 4.5-1, 4.5-2),
    their hyperbolic forms for z < 0 and the series near 0 (truncation < 1e-18 there)."""
    if abs(z) < 1e-2:
        c = 0.5 - z / 24.0 + z * z / 720.0 - z ** 3 / 40320.0 + z ** 4 / 3628800.0
        s = 1.0 / 6.0 - z / 120.0 + z * z / 5040.0 - z ** 3 / 362880.0 + z ** 4 / 39916800.0
        return c, s
    if z > 0.0:
        w = math.sqrt(z)
        return (1.0 - math.cos(w)) / z, (w - math.sin(w)) / (w * z)
    w = math.sqrt(-z)
    return (math.cosh(w) - 1.0) / (-z), (math.sinh(w) - w) / (w * -z)


@njit(cache=True, error_model="numpy")
def universal_anomaly(mu, r0, sigma0, alpha, dt):
    """chi of the universal Kepler equation (BMW 4.4-14) at time dt (s) from r0 (m),
    sigma0 = r0.v0/sqrt(mu) and alpha = 1/a (1/m); Laguerre-Conway with n = 5."""
    smu = math.sqrt(mu)
    if alpha > 1e-14 / r0:  # ellipse: a first guess from the mean motion
        chi = smu * dt * alpha
    elif alpha < -1e-14 / r0:  # hyperbola (Vallado's guess, eq. 2-63), or a rough one
        a = 1.0 / alpha
        sg = 1.0 if dt >= 0.0 else -1.0
        arg = -2.0 * mu * alpha * dt / (sigma0 * smu + sg * math.sqrt(-mu * a) * (1.0 - r0 * alpha))
        chi = sg * math.sqrt(-a) * math.log(arg) if arg > 0.0 else smu * dt / r0
    else:
        chi = smu * dt / r0
    n = 5.0
    k = 1.0 - alpha * r0
    for _ in range(200):
        z = alpha * chi * chi
        c, s = stumpff(z)
        F = sigma0 * chi * chi * c + k * chi ** 3 * s + r0 * chi - smu * dt
        dF = sigma0 * chi * (1.0 - z * s) + k * chi * chi * c + r0  # = r
        ddF = sigma0 * (1.0 - z * c) + k * chi * (1.0 - z * s)
        disc = abs((n - 1.0) ** 2 * dF * dF - n * (n - 1.0) * F * ddF)
        den = dF + math.sqrt(disc) if dF >= 0.0 else dF - math.sqrt(disc)
        delta = n * F / den
        chi -= delta
        if abs(delta) <= 1e-15 * max(1.0, abs(chi)):
            break
    return chi


@njit(cache=True, error_model="numpy")
def kepler(mu, x, y, z, vx, vy, vz, dt):
    """The state (m, m/s) dt seconds after (x, y, z, vx, vy, vz) on its conic."""
    r0 = math.sqrt(x * x + y * y + z * z)
    v2 = vx * vx + vy * vy + vz * vz
    smu = math.sqrt(mu)
    sigma0 = (x * vx + y * vy + z * vz) / smu
    alpha = 2.0 / r0 - v2 / mu
    if alpha > 1e-14 / r0:  # whole revolutions of an ellipse take the state back to itself
        period = TWO_PI / (smu * alpha ** 1.5)
        dt = dt - period * math.floor(dt / period + 0.5)
    chi = universal_anomaly(mu, r0, sigma0, alpha, dt)
    zz = alpha * chi * chi
    c, s = stumpff(zz)
    f = 1.0 - chi * chi * c / r0
    g = dt - chi ** 3 * s / smu
    rx, ry, rz = f * x + g * vx, f * y + g * vy, f * z + g * vz
    r = math.sqrt(rx * rx + ry * ry + rz * rz)
    fd = smu * chi * (zz * s - 1.0) / (r * r0)
    gd = 1.0 - chi * chi * c / r
    return rx, ry, rz, fd * x + gd * vx, fd * y + gd * vy, fd * z + gd * vz


@njit(cache=True, error_model="numpy")
def to_elements(mu, x, y, z, vx, vy, vz):
    """(p, e, i, Omega, omega, nu) of a state (m, rad), with the singular cases of the
    module docstring."""
    hx, hy, hz = y * vz - z * vy, z * vx - x * vz, x * vy - y * vx
    h = math.sqrt(hx * hx + hy * hy + hz * hz)
    r = math.sqrt(x * x + y * y + z * z)
    p = h * h / mu
    rv = x * vx + y * vy + z * vz
    v2 = vx * vx + vy * vy + vz * vz
    # eccentricity vector ((v^2 - mu/r) R - (R.V) V)/mu
    ex = ((v2 - mu / r) * x - rv * vx) / mu
    ey = ((v2 - mu / r) * y - rv * vy) / mu
    ez = ((v2 - mu / r) * z - rv * vz) / mu
    e = math.sqrt(ex * ex + ey * ey + ez * ez)
    hxy = math.sqrt(hx * hx + hy * hy)
    inc = math.atan2(hxy, hz)
    node = math.atan2(hx, -hy) if hxy > EQUATORIAL * h else 0.0
    # in-plane basis: N (towards the node) and M = W x N, W = H/h
    nx, ny = math.cos(node), math.sin(node)
    wx, wy, wz = hx / h, hy / h, hz / h
    mx, my, mz = -wz * ny, wz * nx, wx * ny - wy * nx
    u = math.atan2(x * mx + y * my + z * mz, x * nx + y * ny)  # argument of latitude
    if e < CIRCULAR:
        return p, e, inc, node, 0.0, u % TWO_PI
    # e sin nu = h (R.V)/(mu r), e cos nu = p/r - 1 (accurate at every anomaly)
    nu = math.atan2(h * rv / (mu * r), p / r - 1.0)
    omega = math.atan2(ex * mx + ey * my + ez * mz, ex * nx + ey * ny)
    if e > 1.0 - 1e-9:  # a hyperbola or parabola: nu keeps its sign (before or after pericentre)
        return p, e, inc, node, omega % TWO_PI, nu
    return p, e, inc, node, omega % TWO_PI, nu % TWO_PI


@njit(cache=True, error_model="numpy")
def from_elements(mu, p, e, inc, node, omega, nu):
    """Position and velocity (m, m/s) from (p, e, i, Omega, omega, nu)."""
    u = omega + nu
    r = p / (1.0 + e * math.cos(nu))
    cn, sn, ci, si = math.cos(node), math.sin(node), math.cos(inc), math.sin(inc)
    cu, su = math.cos(u), math.sin(u)
    nx, ny = cn, sn
    mx, my, mz = -sn * ci, cn * ci, si
    k = math.sqrt(mu / p)
    a = -k * (su + e * math.sin(omega))
    b = k * (cu + e * math.cos(omega))
    return (r * (cu * nx + su * mx), r * (cu * ny + su * my), r * su * mz,
            a * nx + b * mx, a * ny + b * my, b * mz)
