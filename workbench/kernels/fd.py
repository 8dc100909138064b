"""Central-difference steps over the state block, for the compiled fallbacks of missing
Jacobians, Hessians and gradients (generated code calls :func:`fd_step`).

The step is 6e-6 (about the cube root of the float64 epsilon, the optimum of a central
difference) times the component's size, taken as the larger of its own magnitude and
1e-3 of the magnitude of the vector it belongs to, so that a component at zero is not
perturbed by nothing."""

import math

from .jit import njit  # deferred: compiled when the first flight needs it

# first slot and length of the vector each state slot belongs to (kernels.layout)
_GROUP = (0, 0, 0, 3, 3, 3, 6, 7, 7, 7, 10, 10, 10, 13, 14, 15, 16)
_GLEN = (3, 3, 3, 3, 3, 3, 1, 3, 3, 3, 3, 3, 3, 1, 1, 1, 1)

REL = 6e-6


@njit(cache=True, error_model="numpy")
def fd_step(y, i):
    """Central-difference step of state slot i at y."""
    g = _GROUP[i]
    s = 0.0
    for j in range(g, g + _GLEN[i]):
        s += y[j] * y[j]
    base = max(abs(y[i]), 1e-3 * math.sqrt(s))
    if base == 0.0:
        base = 1e-6
    return REL * base
