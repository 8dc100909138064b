"""Unnormalized spherical-harmonic gravity, compiled: potential, acceleration, Jacobian.

The potential of MAESTRO's FIELD2 (CR-132910 l. 3467),

    U = (GM/r) {1 + sum_{n>=1} (R/r)^n sum_{m=0}^{n} P_n^m(sin beta) (C_nm cos m lambda + S_nm sin m lambda)},

with unnormalized associated Legendre functions without the Condon-Shortley phase
(P_2^2 = 3 (1 - x^2), SPNM l. 7990), is evaluated through Cunningham's solid harmonics
V_nm, W_nm = (R/r)^(n+1) P_n^m(sin beta) {cos, sin}(m lambda), by the recursions of
Montenbruck and Gill (*Satellite Orbits*, 2000, eqs. (3.29)-(3.31)):

    V_mm = (2m - 1) [(x R/r^2) V_{m-1,m-1} - (y R/r^2) W_{m-1,m-1}],  W_mm likewise,
    V_nm = [(2n - 1) (z R/r^2) V_{n-1,m} - (n + m - 1) (R^2/r^2) V_{n-2,m}] / (n - m),

and the acceleration from the degree-(n+1) terms (their eq. (3.33)), free of the
singularities of the latitude-longitude chain rule at the poles. Everything is rational in
x, y, z but V_00 = R/r, so the same code run on complex numbers gives the Jacobian by the
complex step, exact to rounding: da/dx_j = Im a(x + i h e_j) / h (Squire and Trapp, SIAM
Review 40, 1998).

Coefficient arrays C[n, m], S[n, m] (n, m <= N) are read from the parameter vector at
``base``: C row-major (N+1)^2, then S. The central term (n = 0) is the point-mass term's.
"""

import math

import numpy as np
from .jit import njit  # deferred: compiled when the first flight needs it


@njit(cache=True)
def solid_harmonics(x, y, z, R, N, M, V, W):
    """V[n, m], W[n, m] for n <= N, m <= min(n, M), in arrays of x's type."""
    r2 = x * x + y * y + z * z
    rho = R * R / r2
    x0, y0, z0 = R * x / r2, R * y / r2, R * z / r2
    V[0, 0] = R / r2 ** 0.5
    W[0, 0] = 0.0 * x
    for m in range(min(N, M) + 1):
        if m > 0:
            V[m, m] = (2 * m - 1) * (x0 * V[m - 1, m - 1] - y0 * W[m - 1, m - 1])
            W[m, m] = (2 * m - 1) * (x0 * W[m - 1, m - 1] + y0 * V[m - 1, m - 1])
        if m + 1 <= N:
            V[m + 1, m] = (2 * m + 1) * z0 * V[m, m]
            W[m + 1, m] = (2 * m + 1) * z0 * W[m, m]
        for n in range(m + 2, N + 1):
            V[n, m] = ((2 * n - 1) * z0 * V[n - 1, m] - (n + m - 1) * rho * V[n - 2, m]) / (n - m)
            W[n, m] = ((2 * n - 1) * z0 * W[n - 1, m] - (n + m - 1) * rho * W[n - 2, m]) / (n - m)


@njit(cache=True)
def _field(x, y, z, gm, R, nmin, nmax, mmax, p, base, V, W):
    solid_harmonics(x, y, z, R, nmax + 1, mmax + 1, V, W)
    k = nmax + 1
    s0 = base + k * k
    ax = 0.0 * x
    ay = 0.0 * x
    az = 0.0 * x
    for n in range(nmin, nmax + 1):
        for m in range(min(n, mmax) + 1):
            C = p[base + n * k + m]
            S = p[s0 + n * k + m]
            if C == 0.0 and S == 0.0:
                continue
            if m == 0:
                ax -= C * V[n + 1, 1]
                ay -= C * W[n + 1, 1]
            else:
                f = (n - m + 2) * (n - m + 1)
                ax += 0.5 * ((-C * V[n + 1, m + 1] - S * W[n + 1, m + 1])
                             + f * (C * V[n + 1, m - 1] + S * W[n + 1, m - 1]))
                ay += 0.5 * ((-C * W[n + 1, m + 1] + S * V[n + 1, m + 1])
                             + f * (-C * W[n + 1, m - 1] + S * V[n + 1, m - 1]))
            az += (n - m + 1) * (-C * V[n + 1, m] - S * W[n + 1, m])
    g = gm / (R * R)
    return g * ax, g * ay, g * az


@njit(cache=True)
def acceleration(x, y, z, gm, R, nmin, nmax, mmax, p, base):
    """The field's acceleration (m/s^2) at the body-fixed position (m), degrees nmin..nmax."""
    V = np.zeros((nmax + 2, nmax + 2))
    W = np.zeros((nmax + 2, nmax + 2))
    return _field(x, y, z, gm, R, nmin, nmax, mmax, p, base, V, W)


@njit(cache=True)
def add_jacobian(x, y, z, gm, R, nmin, nmax, mmax, p, base, J):
    """J[i, j] += d a_i / d x_j (body-fixed), by the complex step."""
    V = np.zeros((nmax + 2, nmax + 2), dtype=np.complex128)
    W = np.zeros((nmax + 2, nmax + 2), dtype=np.complex128)
    h = 1e-30 * math.sqrt(x * x + y * y + z * z)
    for j in range(3):
        cx = complex(x, h) if j == 0 else complex(x, 0.0)
        cy = complex(y, h) if j == 1 else complex(y, 0.0)
        cz = complex(z, h) if j == 2 else complex(z, 0.0)
        a = _field(cx, cy, cz, gm, R, nmin, nmax, mmax, p, base, V, W)
        for i in range(3):
            J[i, j] += a[i].imag / h


@njit(cache=True)
def potential(x, y, z, gm, R, nmin, nmax, mmax, p, base):
    """The field's part of U (m^2/s^2; the central GM/r excluded for nmin >= 1)."""
    V = np.zeros((nmax + 1, nmax + 1))
    W = np.zeros((nmax + 1, nmax + 1))
    solid_harmonics(x, y, z, R, nmax, mmax, V, W)
    k = nmax + 1
    u = 0.0
    for n in range(nmin, nmax + 1):
        for m in range(min(n, mmax) + 1):
            u += p[base + n * k + m] * V[n, m] + p[base + k * k + n * k + m] * W[n, m]
    return gm / R * u
