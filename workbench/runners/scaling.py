"""The typical magnitude of each level-1 variable, what a solver divides X by.

A shooting solver works best on variables and residuals of order one. The residuals are
already weighted by eq. (94) (tau of eq. (93)); the variables are scaled here from the
case's canonical units (:mod:`workbench.engine.canonical`: the departure's length
L = |R_0|, the circular speed V = sqrt(mu/L), the time L/V and the initial mass M), in which
the costates of a fuel-optimal problem are comparable (Lambda ~ M/V, Lambda_r ~ M/L,
lambda_m ~ 1). The adjoint vector's scale is free (any positive multiple is the same
extremal), so the costate variables share one magnitude: their norm in canonical units.
"""

from __future__ import annotations

import math

import numpy as np

from .. import quantities as Q
from ..engine.canonical import CanonicalUnits

#: the costate inputs: NBODY's LAMDA, and the alternative set of eqs. (74)-(79)
DIRECT_COSTATES = tuple(f"costate.lambda_v.{a}" for a in "xyz") + tuple(f"costate.lambda_r.{a}" for a in "xyz") \
    + ("costate.lambda_m",)
ALTERNATIVE_COSTATES = ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0")


def is_costate(name: str) -> bool:
    return name in DIRECT_COSTATES or name in ALTERNATIVE_COSTATES


def variable_scales(units: CanonicalUnits, names, x, fixed: dict | None = None) -> np.ndarray:
    """Typical magnitudes (SI) of the level-1 variables ``names`` at X = ``x``.

    Costates of the direct set (LAMDA) share the norm g of the whole costate vector in
    canonical units (the varied ones at ``x``, the others from ``fixed``): each gets
    g times its unit. Angles of the alternative set get their unit (psi0: 1 rad, psi_dot0:
    1/time); its kappa terms the larger of their value and unit. Physical variables get
    their canonical unit (length, speed, time, mass) or, without one, the larger of
    |x_j| and the catalogue's typical scale."""
    fixed = fixed or {}
    direct = {n: v for n, v in fixed.items() if n in DIRECT_COSTATES}
    direct.update({n: float(v) for n, v in zip(names, x) if n in DIRECT_COSTATES})
    g = math.sqrt(sum((v / units.costate_unit(n)) ** 2 for n, v in direct.items())) or 1.0
    out = []
    for n, v in zip(names, x):
        if n in DIRECT_COSTATES:
            out.append(g * units.costate_unit(n))
        elif n in ALTERNATIVE_COSTATES:
            u = units.costate_unit(n)
            out.append(u if n in ("psi0", "psi_dot0") else max(abs(v), u))
        else:
            u = units.unit_of(n)
            out.append(u if u is not None else max(abs(v), Q.get(n).scale))
    return np.array(out, dtype=float)
