"""MAESTRO's element equations as a formulation of the engine: the variation of
parameters in Gauss's form on the set a case chooses (CR-132910 l. 3355-3397; inventory
3.8, with its corrections of the printed rates):

* ``set: u`` (METH 7, "integrals e cos omega, omega + f"): p, e cos omega, e sin omega,
  u = omega + f, i, Omega; regular at e = 0 (not at i = 0);
* ``set: true-anomaly`` (METH 3, NICE/True): p, e, f, omega, i, Omega; singular at e = 0, i = 0.

NICE/Mean (METH 4) is the ``orbit-elements`` formulation (NBODY's eqs. (109)-(114) on the
same Gauss equations, with its temporary rectangular integration). The rates come from the
perturbing acceleration (the total of the case's force terms less the central point mass)
by the kernels of :mod:`workbench.kernels.propagators`, which the library loop
(``workbench.propagation.elements``) uses too. The force kernels see the Cartesian state;
records are Cartesian.

The step control measures the elements' vectors (p; the eccentricity pair or e; the
angles; i and Omega) with the integrator's ``atol + rtol |group|``: ``atol`` is then in the
elements' units (m for p, 1 for e, rad), so set it to about 1e-14 rather than to a
Cartesian case's metre-sized value.
"""

from __future__ import annotations

import numpy as np

from workbench.kernels import propagators as K
from workbench.kernels.jit import njit
from workbench.kernels.layout import D_MODE, IC, IM, IMD, IR, IV, NY, P_MU
from workbench.options import Option
from workbench.plugin import kernel


@kernel
def _u_cartesian(t, ye, y, p, o, d):
    st = K.u_set_to_cartesian(p[P_MU], ye[0], ye[1], ye[2], ye[3], ye[4], ye[5])
    for i in range(NY):
        y[i] = ye[i]
    for i in range(6):
        y[i] = st[i]


@kernel
def _true_cartesian(t, ye, y, p, o, d):
    st = K.true_set_to_cartesian(p[P_MU], ye[0], ye[1], ye[2], ye[3], ye[4], ye[5])
    for i in range(NY):
        y[i] = ye[i]
    for i in range(6):
        y[i] = st[i]


@kernel
def _u_rates(ye, y, ax, ay, az, mu, dy):
    """METH 7's rates from the perturbing part of the total acceleration."""
    r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2]
    k = mu / (r2 * np.sqrt(r2))
    K.u_set_rates(mu, ye, ax + k * y[0], ay + k * y[1], az + k * y[2], dy)


@kernel
def _true_rates(ye, y, ax, ay, az, mu, dy):
    """METH 3's rates from the perturbing part of the total acceleration."""
    r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2]
    k = mu / (r2 * np.sqrt(r2))
    K.true_set_rates(mu, ye, ax + k * y[0], ay + k * y[1], az + k * y[2], dy)


@njit(cache=True)
def _to_cartesian_rows(code, Y, mu):
    for r in range(Y.shape[0]):
        s = Y[r]
        if code == 0:
            st = K.u_set_to_cartesian(mu[r], s[0], s[1], s[2], s[3], s[4], s[5])
        else:
            st = K.true_set_to_cartesian(mu[r], s[0], s[1], s[2], s[3], s[4], s[5])
        for i in range(6):
            s[i] = st[i]


class _UKernels:
    to_cartesian = _u_cartesian
    rates = _u_rates


class _TrueKernels:
    to_cartesian = _true_cartesian
    rates = _true_rates


SETS = {"u": (_UKernels, 0), "true-anomaly": (_TrueKernels, 1)}


class ElementSets:
    """The element equations of METH 7 (``set: u``) or METH 3 (``set: true-anomaly``) for coasting or
    specified-thrust flights (no optimal steering); any force terms, any integrator."""

    description = ("element equations (MAESTRO METH 7: p, e cos w, e sin w, u, i, Omega; or METH 3: "
                   "p, e, f, w, i, Omega), Gauss's form with the corrected rates (l. 3355-3397)")
    options = (
        Option("set", str, "u", choices=tuple(SETS),
               description="u: METH 7 (regular at e = 0); true-anomaly: METH 3 (NICE/True, singular at e = 0)"),
    )
    cartesian = False
    supports_costates = False
    kernels = _UKernels
    error_groups = ((0, 1), (1, 2), (3, 1), (4, 2), (IM, 1))  # set u's (set true-anomaly's in __init__)

    def __init__(self, set="u"):  # noqa: A002 (the case's key)
        self.set = set
        self.kernels, self._code = SETS[set]
        if set == "true-anomaly":
            self.error_groups = ((0, 1), (1, 1), (2, 1), (3, 1), (4, 2), (IM, 1))

    def emit_rates(self, emit, indent: int, ref=None) -> None:
        emit(f"{ref(self.kernels.rates)}(ye, y, ax, ay, az, p[{P_MU}], dy)", indent)
        emit(f"dy[{IM}] = eps * mdot\ndy[{IC}] = 0.0\ndy[{IMD}] = 0.0", indent)

    # the engine's hooks of a non-Cartesian formulation (workbench.engine.flight)
    def enter(self, t, y, p, d) -> None:
        """At a segment start: the elements of the Cartesian state (d[D_MODE] = 1 marks them)."""
        mu, s = float(p[P_MU]), tuple(map(float, y[IR:IV + 3]))
        y[:6] = K.u_set_from_cartesian(mu, *s) if self._code == 0 else K.true_set_from_cartesian(mu, *s)
        d[D_MODE] = 1

    def leave(self, t, y, p, d) -> None:
        if not d[D_MODE]:
            return
        row = np.ascontiguousarray(y[:NY]).reshape(1, NY).copy()
        _to_cartesian_rows(self._code, row, np.array([float(p[P_MU])]))
        y[:NY] = row[0]
        d[D_MODE] = 0

    def records_to_cartesian(self, t, Y, D, mu) -> None:
        """The records that hold elements (d[D_MODE] = 1) as Cartesian states, in place."""
        rows = np.flatnonzero(D[:, D_MODE] == 1)
        sub = np.ascontiguousarray(Y[rows])
        _to_cartesian_rows(self._code, sub, np.ascontiguousarray(mu[rows], dtype=float))
        Y[rows] = sub
