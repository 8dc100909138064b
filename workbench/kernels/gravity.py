"""The point-mass pieces every gravity term shares: the gravity gradient, its product with
the primer and the Hessian of Lambda . a, for a point mass mu at the relative position
D = R - R_body (the central body: R_body = 0).

``a = -mu D/d^3``; ``da/dR = mu/d^3 (3 D D^T/d^2 - I)``; ``(da/dR)^T L = mu/d^3 (3 (L.D) D/d^2 - L)``;
``d/dR_k [(da/dR)^T L]_i = 3 mu (L_k D_i + L_i D_k + (L.D) delta_ik)/d^5 - 15 mu (L.D) D_i D_k/d^7``.
"""

import math

from .jit import njit  # deferred: compiled when the first flight needs it


@njit(cache=True, error_model="numpy")
def add_gradient(mu, dx, dy, dz, J):
    """J[0:3, 0:3] += da/dR."""
    d2 = dx * dx + dy * dy + dz * dz
    d3 = d2 * math.sqrt(d2)
    D = (dx, dy, dz)
    for i in range(3):
        for j in range(3):
            g = 3.0 * mu * D[i] * D[j] / (d3 * d2)
            if i == j:
                g -= mu / d3
            J[i, j] += g


@njit(cache=True, error_model="numpy")
def gradient_times(mu, dx, dy, dz, L):
    """(da/dR)^T L, a 3-tuple."""
    d2 = dx * dx + dy * dy + dz * dz
    k = mu / (d2 * math.sqrt(d2))
    ldr = 3.0 * (L[0] * dx + L[1] * dy + L[2] * dz) / d2
    return k * (ldr * dx - L[0]), k * (ldr * dy - L[1]), k * (ldr * dz - L[2])


@njit(cache=True, error_model="numpy")
def add_hessian(mu, dx, dy, dz, L, H):
    """H[0:3, 0:3] += d2(L . a)/dR2."""
    D = (dx, dy, dz)
    d2 = dx * dx + dy * dy + dz * dz
    d5 = d2 * d2 * math.sqrt(d2)
    d7 = d5 * d2
    ldr = L[0] * dx + L[1] * dy + L[2] * dz
    for i in range(3):
        for k in range(3):
            v = 3.0 * mu * (L[k] * D[i] + L[i] * D[k]) / d5 - 15.0 * mu * ldr * D[i] * D[k] / d7
            if i == k:
                v += 3.0 * mu * ldr / d5
            H[i, k] += v


@njit(cache=True, error_model="numpy")
def hessian_times(mu, dx, dy, dz, L, v):
    """sum_k d[(da/dR)^T L]_i / dR_k v_k (the Hessian of L . a applied to v), a 3-tuple."""
    d2 = dx * dx + dy * dy + dz * dz
    d5 = d2 * d2 * math.sqrt(d2)
    d7 = d5 * d2
    ld = L[0] * dx + L[1] * dy + L[2] * dz
    dv = dx * v[0] + dy * v[1] + dz * v[2]
    lv = L[0] * v[0] + L[1] * v[1] + L[2] * v[2]
    c = 3.0 * mu / d5
    q = 15.0 * mu * ld * dv / d7
    return (c * (lv * dx + L[0] * dv + ld * v[0]) - q * dx, c * (lv * dy + L[1] * dv + ld * v[1]) - q * dy,
            c * (lv * dz + L[2] * dv + ld * v[2]) - q * dz)
