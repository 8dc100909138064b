"""Compiled right-hand side of NBODY's state, adjoint and sensitivity equations.

Equations (TN D-7543):

* state (45a)-(45c): ``V' = -mu R/r^3 + eps (c |mdot0| zeta / m) T``, ``R' = V``,
  ``m' = eps mdot0 zeta`` with ``mdot0 < 0`` and zeta = P/P_r (1 for constant power);
  (45d)-(45e): ``c' = mdot0' = 0``.
* adjoint (46a)-(46c): ``Lambda' = -Lambda_r``,
  ``Lambda_r' = mu/r^3 [Lambda - 3 (Lambda.R) R / r^2] + (eps mdot0 zeta' kappa / r) R``,
  ``lambda_m' = -m' c lambda / m^2``.
* adjoint of c (46e): ``lambda_c' = mdot lambda / m`` (needed by the transversality
  condition T_c of eq. (70b); (lambda_c)_0 = 0, eq. (73)).
* specified angle programs: alpha(t) of eq. (41) from the ALFCOE table (``p[P_ALPHA_TIME]``,
  written into ``p[P_ALPHA]`` at each evaluation), and the best of a set of fixed angles
  (ALF, eqs. (50)-(52); the one in use is ``p[P_ALF_ACTIVE]``, switched by the integrator);
  the adjoint equations stay those of eq. (46).
* switching function (47): ``kappa = c lambda / m - lambda_m``; its rate (84)
  ``kappa' = -c (Lambda.Lambda_r) / (m lambda)`` does not depend on the engine state.
* optimal steering (48): ``T = Lambda / lambda``; engine on-off (49a)-(49b) from the sign
  of kappa, held constant over an integration step and switched at located events.
* specified steering (43)-(44): ``T = cos a V_r/|V_r| + sin a sin b H/|H| + sin a cos b B/|B|``
  with ``H = R x V_r``, ``B = V_r x H`` and V_r the velocity relative to the rotating
  atmosphere, eq. (34) (V itself when the central body does not rotate).
* Earth and aerodynamic terms (eqs. (29)-(40)): one call to
  :func:`workbench.kernels.earth_forces.earth_acceleration`, made only when ``p[P_EARTH]``
  is set; the adjoint equations ignore them (l. 462) and :func:`jacobian` has no terms
  for them (level 1 uses finite-difference partials then).

The sensitivity columns obey ``S' = A S`` with ``A = df/dy`` (the variational equations,
NBODY's eqs. (81a)-(81i) in matrix form); jumps at engine switches are applied by the
integrator (eq. (82)). Everything is SI; see :mod:`workbench.kernels.layout`.
"""

import math

import numpy as np
from numba import njit

from .earth_forces import earth_acceleration
from .electric import solar_power_ratio_piece
from .layout import (
    IC,
    ILC,
    ILM,
    ILR,
    ILV,
    IM,
    IMD,
    IR,
    IV,
    NY,
    P_ALF0,
    P_ALF_ACTIVE,
    P_ALF_N,
    P_ALPHA,
    P_ALPHA_TABLE,
    P_ALPHA_TIME,
    P_ALPHAC,
    P_BETA,
    P_EARTH,
    P_MU,
    P_OMEGA,
    P_POWER_ZONE,
    P_SOLAR,
    P_STEER,
    STEER_OPTIMAL,
    STEER_SPECIFIED,
)

@njit(cache=True)
def power_ratio(r, p):
    """Power ratio zeta = P/P_r and d zeta/dr (1/m): 1 for constant power, eq. (8) solar.

    With solar power the piece of eq. (8) is ``p[P_POWER_ZONE]`` (electric.ZONE_*), held
    constant over an integration step and switched by the integrator at the located
    crossings of 0.13 and 0.652 AU; 0 (ZONE_FROM_R) takes the piece that contains r."""
    if p[P_SOLAR] == 0.0:
        return 1.0, 0.0
    z, dz, _ = solar_power_ratio_piece(r, int(p[P_POWER_ZONE]))
    return z, dz


@njit(cache=True)
def power_ratio_curvature(r, p):
    """d^2 zeta/dr^2 (1/m^2), eq. (8) (piece ``p[P_POWER_ZONE]``); 0 for constant power."""
    if p[P_SOLAR] == 0.0:
        return 0.0
    return solar_power_ratio_piece(r, int(p[P_POWER_ZONE]))[2]


@njit(cache=True)
def alpha_of_time(t, p):
    """Specified thrust angle alpha(t) = a10 + a11 t + a12 t^2 (rad), eq. (41), from the
    ALFCOE table at ``p[P_ALPHA_TABLE]`` (n, t_1, (a10, a11, a12)_1, t_2, ..., t_(n+1));
    set i applies on (t_i, t_(i+1)), the first set before t_1 and the last after t_(n+1)."""
    base = P_ALPHA_TABLE
    n = int(p[base])
    i = 0
    while i < n - 1 and t >= p[base + 1 + 4 * (i + 1)]:
        i += 1
    k = base + 2 + 4 * i
    return p[k] + t * (p[k + 1] + t * p[k + 2])


@njit(cache=True)
def kappa(y):
    """Switching function kappa = c lambda / m - lambda_m, eq. (47)."""
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    return y[IC] * lam / y[IM] - y[ILM]


@njit(cache=True)
def kappa_dot(y):
    """Rate of the switching function, eq. (84): -c (Lambda . Lambda_r) / (m lambda)."""
    lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    dot = y[ILV] * y[ILR] + y[ILV + 1] * y[ILR + 1] + y[ILV + 2] * y[ILR + 2]
    return -y[IC] * dot / (y[IM] * lam)


@njit(cache=True)
def thrust_direction(y, p):
    """Unit thrust vector T as a tuple: eq. (48) optimal, eq. (43) specified; with a set of
    fixed angles (ALF, eqs. (50)-(52)) the angle ``p[P_ALF_ACTIVE]`` of the set."""
    if p[P_STEER] == STEER_OPTIMAL:
        if p[P_ALF_N] > 0.0:
            return angle_direction(y, p, p[P_ALF0 + int(p[P_ALF_ACTIVE])])
        lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
        return y[ILV] / lam, y[ILV + 1] / lam, y[ILV + 2] / lam
    return angle_direction(y, p, p[P_ALPHA])


@njit(cache=True)
def fixed_angle_score(y, p, i):
    """Lambda . T_i for fixed angle i of the ALF set, eqs. (50)-(51) (kg s/m): the set's
    best direction maximises it."""
    tx, ty, tz = angle_direction(y, p, p[P_ALF0 + i])
    return y[ILV] * tx + y[ILV + 1] * ty + y[ILV + 2] * tz


@njit(cache=True)
def best_fixed_angle(y, p):
    """Index of the fixed angle that maximises Lambda . T_i, eq. (50)."""
    best = 0
    score = fixed_angle_score(y, p, 0)
    for i in range(1, int(p[P_ALF_N])):
        s = fixed_angle_score(y, p, i)
        if s > score:
            best, score = i, s
    return best


@njit(cache=True)
def angle_direction(y, p, alpha):
    """T of eq. (43) for the thrust angle ``alpha`` (rad) from the relative velocity, or
    from the local horizontal (alpha_c, eq. (44)) when ``p[P_ALPHAC]`` is set; out-of-plane
    angle ``p[P_BETA]``. In 2-D this is eq. (52): psi = pi/2 + theta - (alpha + gamma)."""
    rx, ry, rz = y[IR], y[IR + 1], y[IR + 2]
    # the angles refer to the velocity relative to the rotating atmosphere, V_r of eq. (34)
    # (eqs. (42)-(43)); V_r = V when the central body does not rotate (p[P_OMEGA] = 0)
    om = p[P_OMEGA]
    vx, vy, vz = y[IV] + om * ry, y[IV + 1] - om * rx, y[IV + 2]
    hx, hy, hz = ry * vz - rz * vy, rz * vx - rx * vz, rx * vy - ry * vx
    bx, by, bz = vy * hz - vz * hy, vz * hx - vx * hz, vx * hy - vy * hx
    vn = math.sqrt(vx * vx + vy * vy + vz * vz)
    hn = math.sqrt(hx * hx + hy * hy + hz * hz)
    bn = math.sqrt(bx * bx + by * by + bz * bz)
    if p[P_ALPHAC] != 0.0:
        # eq. (44): alpha = alpha_c - gamma, gamma the path angle.
        r = math.sqrt(rx * rx + ry * ry + rz * rz)
        gamma = math.asin(min(1.0, max(-1.0, (rx * vx + ry * vy + rz * vz) / (r * vn))))
        alpha = alpha - gamma
    beta = p[P_BETA]
    ca, sa = math.cos(alpha), math.sin(alpha)
    sb, cb = math.sin(beta), math.cos(beta)
    return (ca * vx / vn + sa * sb * hx / hn + sa * cb * bx / bn,
            ca * vy / vn + sa * sb * hy / hn + sa * cb * by / bn,
            ca * vz / vn + sa * sb * hz / hn + sa * cb * bz / bn)


@njit(cache=True)
def rhs(t, y, p, eps, k, dy):
    """Time derivative of the state block and of ``k`` sensitivity columns.

    Parameters
    ----------
    t : float, s (the equations are autonomous; kept for the integrator interface)
    y : float64[NY + k*NY]
    p : float64[NP] parameter vector (layout.P_*)
    eps : float, engine indicator (1 on, 0 off), constant over the step
    k : int, number of sensitivity columns
    dy : float64[NY + k*NY], written
    """
    mu = p[P_MU]
    x, yy, z = y[IR], y[IR + 1], y[IR + 2]
    r2 = x * x + yy * yy + z * z
    r = math.sqrt(r2)
    r3 = r2 * r
    m = y[IM]
    c = y[IC]
    md0 = y[IMD]
    zeta, dzeta = power_ratio(r, p)
    optimal = p[P_STEER] == STEER_OPTIMAL
    thrusting = eps != 0.0 and p[P_STEER] <= STEER_SPECIFIED
    if p[P_ALPHA_TIME] != 0.0:
        # eq. (41): the programmed angle of this instant, read by thrust_direction
        p[P_ALPHA] = alpha_of_time(t, p)
    if thrusting:
        tx, ty, tz = thrust_direction(y, p)
        acc = -c * md0 * zeta / m  # thrust acceleration, eq. (40) with P/P_r = zeta
        mdot = md0 * zeta
    else:
        tx = ty = tz = 0.0
        acc = 0.0
        mdot = 0.0
    # state equations (45a)-(45c)
    for i in range(3):
        dy[IR + i] = y[IV + i]
    dy[IV] = -mu * x / r3 + acc * tx
    dy[IV + 1] = -mu * yy / r3 + acc * ty
    dy[IV + 2] = -mu * z / r3 + acc * tz
    dy[IM] = mdot
    dy[IC] = 0.0
    dy[IMD] = 0.0
    if p[P_EARTH] != 0.0:
        # oblateness, drag, lift, p A_e thrust loss: eqs. (29)-(40); off for heliocentric cases
        earth_acceleration(y, p, thrusting, (tx, ty, tz), dy)
    lam = 0.0
    kap = 0.0
    ldr = 0.0
    if optimal:
        lam = math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
        kap = c * lam / m - y[ILM]
        ldr = y[ILV] * x + y[ILV + 1] * yy + y[ILV + 2] * z
        solar = 0.0
        if thrusting:
            solar = md0 * dzeta * kap / r  # (eps mdot0 zeta' kappa / r), eq. (46b)
        for i in range(3):
            dy[ILV + i] = -y[ILR + i]
            dy[ILR + i] = mu / r3 * (y[ILV + i] - 3.0 * ldr * y[IR + i] / r2) + solar * y[IR + i]
        dy[ILM] = -mdot * c * lam / (m * m)  # eq. (46c)
        dy[ILC] = mdot * lam / m  # eq. (46e)
    else:
        for i in range(7):
            dy[ILV + i] = 0.0
        dy[ILC] = 0.0
    if k == 0:
        return
    A = np.zeros((NY, NY))
    jacobian(y, p, eps, A)
    for j in range(k):
        base = NY + j * NY
        for i in range(NY):
            s = 0.0
            for l in range(NY):
                a = A[i, l]
                if a != 0.0:
                    s += a * y[base + l]
            dy[base + i] = s


@njit(cache=True)
def jacobian(y, p, eps, A):
    """``A = df/dy`` of :func:`rhs` for the state block (``A`` zeroed on entry).

    Analytic for optimal steering with constant or solar power (the piece of eq. (8) in
    ``p[P_POWER_ZONE]``), lambda_c of eq. (46e) included; for specified steering and for a
    fixed angle of an ALF set the thrust-direction terms are taken by a central difference
    of :func:`thrust_direction` (:func:`_direction_terms`).
    """
    mu = p[P_MU]
    R = y[IR:IR + 3]
    r2 = R[0] ** 2 + R[1] ** 2 + R[2] ** 2
    r = math.sqrt(r2)
    r3 = r2 * r
    r5 = r3 * r2
    m = y[IM]
    c = y[IC]
    md0 = y[IMD]
    zeta, dzeta = power_ratio(r, p)
    optimal = p[P_STEER] == STEER_OPTIMAL
    thrusting = eps != 0.0 and p[P_STEER] <= STEER_SPECIFIED
    # R' = V
    for i in range(3):
        A[IR + i, IV + i] = 1.0
    # gravity gradient -mu/r^3 (I - 3 R R^T / r^2)
    for i in range(3):
        for j in range(3):
            g = 3.0 * mu * R[i] * R[j] / r5
            if i == j:
                g -= mu / r3
            A[IV + i, IR + j] = g
    if optimal:
        L = y[ILV:ILV + 3]
        lam = math.sqrt(L[0] ** 2 + L[1] ** 2 + L[2] ** 2)
        ldr = L[0] * R[0] + L[1] * R[1] + L[2] * R[2]
        # Lambda' = -Lambda_r
        for i in range(3):
            A[ILV + i, ILR + i] = -1.0
        # Lambda_r' = mu/r^3 Lambda - 3 mu (Lambda.R) R / r^5  (+ solar term below)
        for i in range(3):
            for j in range(3):
                dij = 1.0 if i == j else 0.0
                A[ILR + i, ILV + j] = mu / r3 * dij - 3.0 * mu * R[i] * R[j] / r5
                A[ILR + i, IR + j] = (
                    -3.0 * mu * L[i] * R[j] / r5
                    - 3.0 * mu * (R[i] * L[j] + ldr * dij) / r5
                    + 15.0 * mu * ldr * R[i] * R[j] / (r5 * r2)
                )
        if thrusting:
            kap = c * lam / m - y[ILM]
            acc = -c * md0 * zeta / m
            if p[P_ALF_N] > 0.0:
                # a fixed angle of the ALF set: T depends on R, V, not on Lambda
                _direction_terms(y, p, acc, A)
            else:
                # V' thrust term acc * L / lam
                for i in range(3):
                    li = L[i] / lam
                    for j in range(3):
                        dij = 1.0 if i == j else 0.0
                        A[IV + i, ILV + j] += acc * (dij - li * L[j] / lam) / lam
                    A[IV + i, IM] += -acc / m * li
                    A[IV + i, IC] += -md0 * zeta / m * li
                    A[IV + i, IMD] += -c * zeta / m * li
                    for j in range(3):
                        A[IV + i, IR + j] += -c * md0 * dzeta / m * li * R[j] / r
            # lambda_c' = mdot0 zeta lam / m, eq. (46e)
            A[ILC, IMD] = zeta * lam / m
            A[ILC, IM] = -md0 * zeta * lam / (m * m)
            for j in range(3):
                A[ILC, ILV + j] = md0 * zeta * L[j] / (lam * m)
                A[ILC, IR + j] = md0 * dzeta * lam / m * R[j] / r
            # m' = mdot0 zeta
            A[IM, IMD] = zeta
            for j in range(3):
                A[IM, IR + j] = md0 * dzeta * R[j] / r
            # lambda_m' = -mdot0 zeta c lam / m^2
            A[ILM, IC] = -md0 * zeta * lam / (m * m)
            A[ILM, IMD] = -zeta * c * lam / (m * m)
            A[ILM, IM] = 2.0 * md0 * zeta * c * lam / (m * m * m)
            for j in range(3):
                A[ILM, ILV + j] = -md0 * zeta * c * L[j] / (lam * m * m)
                A[ILM, IR + j] += -md0 * dzeta * c * lam / (m * m) * R[j] / r
            if dzeta != 0.0:
                # solar term s R of eq. (46b), s = mdot0 zeta' kappa / r
                s = md0 * dzeta * kap / r
                ds_dr = md0 * kap * (power_ratio_curvature(r, p) / r - dzeta / r2)
                dk_dL = np.empty(3)
                for j in range(3):
                    dk_dL[j] = c * L[j] / (lam * m)
                for i in range(3):
                    A[ILR + i, IR + i] += s
                    for j in range(3):
                        A[ILR + i, IR + j] += ds_dr * R[i] * R[j] / r
                        A[ILR + i, ILV + j] += md0 * dzeta / r * R[i] * dk_dL[j]
                    A[ILR + i, IM] += md0 * dzeta / r * R[i] * (-c * lam / (m * m))
                    A[ILR + i, ILM] += -md0 * dzeta / r * R[i]
                    A[ILR + i, IC] += md0 * dzeta / r * R[i] * lam / m
                    A[ILR + i, IMD] += dzeta * kap / r * R[i]
    elif thrusting:
        # specified steering: thrust acc * T(R, V) with T from eq. (43)
        _direction_terms(y, p, -c * md0 * zeta / m, A)
        # m' = mdot0 zeta
        A[IM, IMD] = zeta
        for j in range(3):
            A[IM, IR + j] = md0 * dzeta * R[j] / r


@njit(cache=True)
def _direction_terms(y, p, acc, A):
    """Terms of ``acc T`` in V' when T = T(R, V) (eq. (43), or a fixed angle of the ALF
    set): the thrust-magnitude terms analytic (m, c, mdot0 and the solar zeta(r)), the
    direction terms by a central difference of :func:`thrust_direction`."""
    R = y[IR:IR + 3]
    r = math.sqrt(R[0] ** 2 + R[1] ** 2 + R[2] ** 2)
    m, c, md0 = y[IM], y[IC], y[IMD]
    zeta, dzeta = power_ratio(r, p)
    T = thrust_direction(y, p)
    for i in range(3):
        A[IV + i, IM] += -acc / m * T[i]
        A[IV + i, IC] += -md0 * zeta / m * T[i]
        A[IV + i, IMD] += -c * zeta / m * T[i]
        for j in range(3):
            A[IV + i, IR + j] += -c * md0 * dzeta / m * T[i] * R[j] / r
    yp = y[:NY].copy()
    for j in range(6):
        h = 1e-7 * max(abs(y[j]), 1e-3 * math.sqrt(y[j - j % 3] ** 2 + y[j - j % 3 + 1] ** 2 + y[j - j % 3 + 2] ** 2))
        yp[j] = y[j] + h
        Tp = thrust_direction(yp, p)
        yp[j] = y[j] - h
        Tm = thrust_direction(yp, p)
        yp[j] = y[j]
        for i in range(3):
            A[IV + i, j] += acc * (Tp[i] - Tm[i]) / (2.0 * h)
