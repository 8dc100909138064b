"""Confluent Hermite interpolation on back values (MAESTRO's INTERP, CR-132910 l. 3863-3954,
with the back values UPDATE keeps, l. 9046-9078).

INTERP builds, for Cowell and Encke, the polynomial through the position, velocity and
acceleration at the last points of the integration (h_{k,j} = phi_{k,j} lambda_j^3, k = 0..2,
its eqs. (1)-(4); several printed details of phi_1 and phi_0 are garbled, inventory sec.
3.12) and takes the velocity from its derivative (eqs. (5)-(6)). That polynomial is the
confluent Hermite interpolant: with m nodes and the values and first ``order - 1``
derivatives at each, the unique polynomial of degree m * order - 1 that matches them. Here it
is built in Newton's form from divided differences on the repeated nodes (a repeated node's
k-th difference is f^(k)/k!), which is the same polynomial without the Lagrange-basis
formulas the manual garbles.
"""

import math

import numpy as np

from .jit import njit


@njit(cache=True, error_model="numpy")
def newton_coefficients(nodes, values, order, z, coef):
    """Divided differences of the confluent table.

    nodes (m,), values (m, order): f, f', f'', ... at each node; z (m * order,) receives
    the repeated nodes and coef (m * order,) the Newton coefficients f[z_0, ..., z_k]."""
    m = nodes.shape[0]
    n = m * order
    q = coef  # column k of the table, overwritten in place from the bottom
    for i in range(n):
        z[i] = nodes[i // order]
        q[i] = values[i // order, 0]
    # the table, one column at a time: q[i] <- f[z_{i-k}, ..., z_i]
    for k in range(1, n):
        for i in range(n - 1, k - 1, -1):
            if z[i] == z[i - k]:  # k + 1 equal nodes: f^(k) / k!
                q[i] = values[i // order, k] / math.gamma(k + 1.0)
            else:
                q[i] = (q[i] - q[i - 1]) / (z[i] - z[i - k])
    return n


@njit(cache=True, error_model="numpy")
def newton_value(x, z, coef, n):
    """(P(x), P'(x)) of the Newton form by Horner's rule."""
    p = coef[n - 1]
    dp = 0.0
    for k in range(n - 2, -1, -1):
        dp = dp * (x - z[k]) + p
        p = p * (x - z[k]) + coef[k]
    return p, dp


@njit(cache=True, error_model="numpy")
def position_velocity(x, nodes, r, v, a, out):
    """Position and velocity at x from the positions, velocities and accelerations at the
    nodes (m,) (r, v, a: (m, 3)): per component the quintic-per-pair confluent Hermite
    polynomial of degree 3m - 1 and its derivative (INTERP, METH 1 and 2)."""
    m = nodes.shape[0]
    vals = np.empty((m, 3))
    z = np.empty(3 * m)
    coef = np.empty(3 * m)
    for c in range(3):
        for j in range(m):
            vals[j, 0] = r[j, c]
            vals[j, 1] = v[j, c]
            vals[j, 2] = a[j, c]
        n = newton_coefficients(nodes, vals, 3, z, coef)
        p, dp = newton_value(x, z, coef, n)
        out[c] = p
        out[3 + c] = dp
