"""Compiled trajectory quantities, addressed by integer code.

These are the trajectory outputs of the quantity catalogue that events (NBODY's LOOKX,
LOOKSW) and level-1 end conditions can refer to. Each is a function of the state block
(layout.NY slots), the time, the parameter vector and a reference travel angle used to
unwrap theta continuously (NBODY's THETA counts revolutions: 262 deg in Example 3).

Angles are returned in radians; the catalogue converts to degrees at the edge.
"""

import math

from numba import njit

from .dynamics import kappa, kappa_dot
from .layout import ILM, ILR, ILV, IM, IR, IV, P_MU, P_RBODY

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
    return math.nan
