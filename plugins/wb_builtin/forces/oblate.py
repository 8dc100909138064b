"""Zonal harmonics J2, J3, J4 of the oblate Earth, TN D-7543 eqs. (29)-(31) (OBLATE).

The term is the oblate acceleration less the point mass (which is its own term): with
``s = z/r`` and ``q = a_e/r``, ``a = -(mu/r^2) [bxy x/r, bxy y/r, bz]`` where bxy and bz
are the brackets of eqs. (30)-(31) less their point-mass parts (1 and s; the J3 sign of
printed eq. (31) corrected, :mod:`workbench.kernels.oblate_earth`).

The Jacobian is analytic: with ``ds/dR = (e_z - s R/r)/r`` and ``dq/dR = -q R/r^2``,
``d(bxy x/r^3)/dR_j = (bxy_s ds/dR_j + bxy_q dq/dR_j) x/r^3 + bxy (delta_xj/r^3 - 3 x R_j/r^5)``
and ``d(bz/r^2)/dR_j = (bz_s ds/dR_j + bz_q dq/dR_j)/r^2 - 2 bz R_j/r^4``. The third
derivatives that the variational equations of full adjoints need are left to the
engine's central differences of this Jacobian. NBODY's reduced adjoints leave the term
out (l. 462).
"""

from __future__ import annotations

import math

from workbench.kernels.oblate_earth import AE, J2, J3, J4
from workbench.plugin import ForceKernels, ForceTerm, Option, P_MU, kernel


@kernel
def _brackets(s, q, j2, j3, j4):
    """bxy - 1, bz - s and their partials in s and q (eqs. (30)-(31) without the point mass)."""
    s2 = s * s
    s3 = s2 * s
    s4 = s2 * s2
    q2 = q * q
    q3 = q2 * q
    q4 = q2 * q2
    bxy = (-1.5 * j2 * q2 * (5.0 * s2 - 1.0) - 2.5 * j3 * q3 * (7.0 * s2 - 3.0) * s
           - 4.375 * j4 * q4 * (9.0 * s4 - 6.0 * s2 + 3.0 / 7.0))
    bxy_s = (-15.0 * j2 * q2 * s - 2.5 * j3 * q3 * (21.0 * s2 - 3.0)
             - 4.375 * j4 * q4 * (36.0 * s3 - 12.0 * s))
    bxy_q = (-3.0 * j2 * q * (5.0 * s2 - 1.0) - 7.5 * j3 * q2 * (7.0 * s2 - 3.0) * s
             - 17.5 * j4 * q3 * (9.0 * s4 - 6.0 * s2 + 3.0 / 7.0))
    bz = (-1.5 * j2 * q2 * (5.0 * s2 - 3.0) * s - 0.5 * j3 * q3 * (35.0 * s4 - 30.0 * s2 + 3.0)
          - 4.375 * j4 * q4 * (9.0 * s4 - 10.0 * s2 + 15.0 / 7.0) * s)
    bz_s = (-1.5 * j2 * q2 * (15.0 * s2 - 3.0) - 0.5 * j3 * q3 * (140.0 * s3 - 60.0 * s)
            - 4.375 * j4 * q4 * (45.0 * s4 - 30.0 * s2 + 15.0 / 7.0))
    bz_q = (-3.0 * j2 * q * (5.0 * s2 - 3.0) * s - 1.5 * j3 * q2 * (35.0 * s4 - 30.0 * s2 + 3.0)
            - 17.5 * j4 * q3 * (9.0 * s4 - 10.0 * s2 + 15.0 / 7.0) * s)
    return bxy, bxy_s, bxy_q, bz, bz_s, bz_q


@kernel
def acceleration(t, y, u, p, o, d, od):
    """The brackets of eqs. (30)-(31) less the point mass, without their partials (the
    Jacobian's); ``-(mu/r^2) [bxy x/r, bxy y/r, bz]``."""
    x, yy, z = y[0], y[1], y[2]
    r2 = x * x + yy * yy + z * z
    r = math.sqrt(r2)
    s = z / r
    s2 = s * s
    q = p[o] / r
    q2 = q * q
    j2, j3, j4 = p[o + 1], p[o + 2], p[o + 3]
    bxy = (-1.5 * j2 * q2 * (5.0 * s2 - 1.0) - 2.5 * j3 * q2 * q * (7.0 * s2 - 3.0) * s
           - 4.375 * j4 * q2 * q2 * (9.0 * s2 * s2 - 6.0 * s2 + 3.0 / 7.0))
    bz = (-1.5 * j2 * q2 * (5.0 * s2 - 3.0) * s - 0.5 * j3 * q2 * q * (35.0 * s2 * s2 - 30.0 * s2 + 3.0)
          - 4.375 * j4 * q2 * q2 * (9.0 * s2 * s2 - 10.0 * s2 + 15.0 / 7.0) * s)
    k = p[P_MU] / r2
    return -k * bxy * x / r, -k * bxy * yy / r, -k * bz


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    mu = p[P_MU]
    R = (y[0], y[1], y[2])
    r2 = R[0] * R[0] + R[1] * R[1] + R[2] * R[2]
    r = math.sqrt(r2)
    r3 = r2 * r
    s = R[2] / r
    q = p[o] / r
    bxy, bxy_s, bxy_q, bz, bz_s, bz_q = _brackets(s, q, p[o + 1], p[o + 2], p[o + 3])
    for j in range(3):
        ds = ((1.0 if j == 2 else 0.0) - s * R[j] / r) / r
        dq = -q * R[j] / r2
        dbxy = bxy_s * ds + bxy_q * dq
        dbz = bz_s * ds + bz_q * dq
        for i in range(2):
            J[i, j] += -mu * (dbxy * R[i] / r3 + bxy * ((1.0 if i == j else 0.0) / r3
                                                        - 3.0 * R[i] * R[j] / (r3 * r2)))
        J[2, j] += -mu * (dbz / r2 - 2.0 * bz * R[j] / (r2 * r2))


class OblateEarth(ForceTerm):
    """Zonal harmonics J2, J3, J4 of the Earth, eqs. (29)-(31) (NBODY's OBLATE = T).

    Table I: a_e = 6 378 160 m, J2 = 1082.7e-6, J3 = -2.56e-6, J4 = -1.58e-6. The frame
    must be Earth-equatorial (l. 367). Outside NBODY's reduced adjoints (l. 462).
    """

    description = "oblate Earth: J2, J3, J4 zonal harmonics, eqs. (29)-(31) (OBLATE); Table I"
    options = (
        Option("j2", float, J2, description="second zonal coefficient"),
        Option("j3", float, J3, description="third zonal coefficient"),
        Option("j4", float, J4, description="fourth zonal coefficient"),
        Option("radius", float, AE, "m", low=1.0, description="equatorial radius a_e of the harmonics"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r",))

    def parameters(self, values):
        return (values["radius"], values["j2"], values["j3"], values["j4"])
