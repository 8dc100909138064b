"""Compiled trajectory quantities, addressed by integer code.

These are the trajectory outputs of the quantity catalogue that events (NBODY's LOOKX,
LOOKSW) and level-1 end conditions can refer to. Each is a function of the state block
(layout.NY slots), the time, the parameter vector and a reference travel angle used to
unwrap theta continuously (NBODY's THETA counts revolutions: 262 deg in Example 3).

Angles are returned in radians; the catalogue converts to degrees at the edge.
"""

import math

from numba import njit

import numpy as np

from .dynamics import kappa, kappa_dot, power_ratio, thrust_direction
from .earth_forces import N_FLIGHT_DATA, flight_data
from .layout import (IC, ILM, ILR, ILV, IM, IMD, IR, IV, P_COAST, P_MU, P_RBODY, P_STEER,
                     STEER_OPTIMAL, STEER_SPECIFIED)

Q_TIME = 0
Q_R = 1
Q_V = 2
Q_GAMMA = 3
Q_THETA = 4
Q_X = 5
Q_Y = 6
Q_Z = 7
Q_VX = 8
Q_VY = 9
Q_VZ = 10
Q_MASS = 11
Q_KAPPA = 12
Q_KAPPA_DOT = 13
Q_ENERGY = 14
Q_LAMBDA = 15
Q_LAMBDA_M = 16
Q_PSI = 17
Q_ALTITUDE = 18
Q_LV_OVER_LM_X = 19
Q_LV_OVER_LM_Y = 20
Q_LV_OVER_LM_Z = 21
Q_PSI_DOT = 22
N_QUANTITIES = 23
# Earth-flight quantities (Mach number, dynamic pressure, ...): code Q_FLIGHT0 + FD_* of
# workbench.kernels.earth_forces, evaluated by :func:`flight_values`
Q_FLIGHT0 = 100


@njit(cache=True)
def unwrap(angle, ref):
    """The value of ``angle + 2 pi n`` closest to ``ref``."""
    twopi = 2.0 * math.pi
    return angle + twopi * math.floor((ref - angle) / twopi + 0.5)


@njit(cache=True)
def evaluate(code, t, y, p, theta_ref):
    """Value of trajectory quantity ``code`` (SI, angles in rad)."""
    x, yy, z = y[IR], y[IR + 1], y[IR + 2]
    vx, vy, vz = y[IV], y[IV + 1], y[IV + 2]
    if code == Q_TIME:
        return t
    if code == Q_R:
        return math.sqrt(x * x + yy * yy + z * z)
    if code == Q_V:
        return math.sqrt(vx * vx + vy * vy + vz * vz)
    if code == Q_GAMMA:
        r = math.sqrt(x * x + yy * yy + z * z)
        v = math.sqrt(vx * vx + vy * vy + vz * vz)
        s = (x * vx + yy * vy + z * vz) / (r * v)
        return math.asin(min(1.0, max(-1.0, s)))
    if code == Q_THETA:
        return unwrap(math.atan2(yy, x), theta_ref)
    if code == Q_X:
        return x
    if code == Q_Y:
        return yy
    if code == Q_Z:
        return z
    if code == Q_VX:
        return vx
    if code == Q_VY:
        return vy
    if code == Q_VZ:
        return vz
    if code == Q_MASS:
        return y[IM]
    if code == Q_KAPPA:
        return kappa(y)
    if code == Q_KAPPA_DOT:
        return kappa_dot(y)
    if code == Q_ENERGY:
        r = math.sqrt(x * x + yy * yy + z * z)
        return 0.5 * (vx * vx + vy * vy + vz * vz) - p[P_MU] / r
    if code == Q_LAMBDA:
        return math.sqrt(y[ILV] ** 2 + y[ILV + 1] ** 2 + y[ILV + 2] ** 2)
    if code == Q_LAMBDA_M:
        return y[ILM]
    if code == Q_PSI:
        return math.atan2(y[ILV + 1], y[ILV])
    if code == Q_ALTITUDE:
        return math.sqrt(x * x + yy * yy + z * z) - p[P_RBODY]
    if code == Q_LV_OVER_LM_X:
        return y[ILV] / y[ILM]
    if code == Q_LV_OVER_LM_Y:
        return y[ILV + 1] / y[ILM]
    if code == Q_LV_OVER_LM_Z:
        return y[ILV + 2] / y[ILM]
    if code == Q_PSI_DOT:
        # psi = atan2(l2, l1); psi' = (l1 l2' - l2 l1') / lambda^2 with Lambda' = -Lambda_r
        l1, l2 = y[ILV], y[ILV + 1]
        return (l2 * y[ILR] - l1 * y[ILR + 1]) / (l1 * l1 + l2 * l2)
    if Q_FLIGHT0 <= code < Q_FLIGHT0 + N_FLIGHT_DATA:
        out = np.empty(N_FLIGHT_DATA)
        flight_values(t, y, p, engine_on(y, p), out)
        return out[code - Q_FLIGHT0]
    return math.nan


@njit(cache=True)
def engine_on(y, p):
    """Engine indicator at a point: off without steering, from the sign of kappa (eq. 49)
    on an optimal arc with coasting allowed, on otherwise."""
    if p[P_STEER] > STEER_SPECIFIED:
        return 0.0
    if p[P_STEER] == STEER_OPTIMAL and p[P_COAST] != 0.0:
        return 1.0 if kappa(y) > 0.0 else 0.0
    return 1.0


@njit(cache=True)
def flight_values(t, y, p, eps, out):
    """Atmospheric-flight outputs (earth_forces.FD_*) with engine indicator ``eps``."""
    thrusting = eps != 0.0 and p[P_STEER] <= STEER_SPECIFIED
    T = (0.0, 0.0, 0.0)
    push = 0.0
    if thrusting:
        T = thrust_direction(y, p)
        r = math.sqrt(y[IR] ** 2 + y[IR + 1] ** 2 + y[IR + 2] ** 2)
        push = -y[IC] * y[IMD] * power_ratio(r, p)[0] / y[IM]  # eq. (40), first term
    flight_data(t, y, p, T, push, thrusting and y[IMD] != 0.0, out)
