"""Built-in formulations of the equations of motion (plugin kind ``formulations``).

A formulation owns the state's meaning and writes its rates into the generated right-hand
side from the composed acceleration. Cowell's is the only one built: the state block is
Cartesian (R, V, m and the adjoints, :mod:`workbench.kernels.layout`), so the force
kernels see it as it is. Orbit elements (variation of parameters) and Encke are later
formulations on the same interface: their ``emit_rates`` turns the perturbing
acceleration into element or deviation rates, and their ``cartesian = False`` makes the
engine hand the force kernels a Cartesian copy of the state.
"""

from __future__ import annotations

from workbench.kernels.layout import IC, ILM, ILR, ILV, IM, IMD, IR, IV


class Cowell:
    """Cowell's method: R' = V, V' = a (sum of the terms), m' = eps mdot; the adjoints and
    the variational equations from the composed Jacobian."""

    description = "Cowell: Cartesian R, V, m integrated directly (TN D-7543 eqs. (45))"
    options = ()
    cartesian = True
    supports_costates = True
    # the vectors of the state block whose relative errors the step control measures
    # (position, velocity, mass, primer, position adjoint, lambda_m; not c, mdot0, lambda_c)
    error_groups = ((IR, 3), (IV, 3), (IM, 1), (ILV, 3), (ILR, 3), (ILM, 1))

    def emit_rates(self, emit, indent: int) -> None:
        """The state rates from ``ax, ay, az`` and ``eps * mdot`` (generated code)."""
        emit(f"dy[{IR}] = y[{IV}]\ndy[{IR + 1}] = y[{IV + 1}]\ndy[{IR + 2}] = y[{IV + 2}]", indent)
        emit(f"dy[{IV}] = ax\ndy[{IV + 1}] = ay\ndy[{IV + 2}] = az", indent)
        emit(f"dy[{IM}] = eps * mdot\ndy[{IC}] = 0.0\ndy[{IMD}] = 0.0", indent)


# --- orbit elements (eqs. (109)-(125), MODEI = +-1, +-2) ---------------------------------------

import math  # noqa: E402

import numpy as np  # noqa: E402

from workbench.kernels import elements as EL  # noqa: E402
from workbench.kernels.layout import D_MODE, NY, P_MU  # noqa: E402
from workbench.options import Option  # noqa: E402
from workbench.plugin import kernel  # noqa: E402


@kernel
def to_cartesian(t, ye, y, p, o, d):
    """The Cartesian state of the integration state: a copy, with R, V from the elements in
    element mode (eqs. (115)-(118), the central body's mu from the header)."""
    for i in range(NY):
        y[i] = ye[i]
    if d[D_MODE] == 1:
        s = EL.to_cartesian(ye[0], ye[1], ye[2], ye[3], ye[4], ye[5], p[P_MU])
        for i in range(6):
            y[i] = s[i]


@kernel
def element_rates(ye, y, ax, ay, az, mu, dy):
    """Gauss's equations (109) from the perturbing part of the acceleration (the total less
    the central body's point mass, eq. (27)'s first term)."""
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    k = mu / (r * r * r)
    rt = EL.rates(ye[0], ye[1], ye[2], ye[3], ye[4], ye[5], y[0], y[1], y[2],
                  ax + k * y[0], ay + k * y[1], az + k * y[2], mu)
    for i in range(6):
        dy[i] = rt[i]


@kernel
def mode_event(t, y, p, o, d):
    """> 0 while the integration mode is right; falls through 0 where it must change: in
    element mode where the state nears e = 0, i = 0, e = 1 or an asymptote (the margin of
    :func:`workbench.kernels.elements.margin`), in rectangular mode where the margin has
    grown past the resumption threshold again (l. 1024: "temporarily")."""
    g = EL.margin(y[0], y[1], y[2], y[3], y[4], y[5], p[P_MU], p[o], p[o + 1], p[o + 2], p[o + 3])
    if d[D_MODE] == 1:
        return g
    return p[o + 4] - g


class _ElementKernels:
    to_cartesian = to_cartesian
    rates = element_rates
    mode_event = mode_event


class OrbitElements:
    """Orbit-element integration (eqs. (109)-(114); NBODY's MODEI = -2 and 1): the six
    elements e, omega, Omega, i, M, p are integrated instead of R and V for trajectories
    without optimal steering, where small perturbations give fewer steps for the same
    accuracy (l. 1017). Near e = 0, i = 0, e = 1 and a hyperbola's asymptotes the
    formulation switches temporarily to rectangular integration, located as an event, with
    the transformations of eqs. (115)-(125) both ways (:mod:`workbench.kernels.elements`); it
    returns to the elements once the margin exceeds ``resume``. The force kernels always see
    the Cartesian state; records are Cartesian."""

    description = ("orbit elements (Gauss's equations (109)-(114)), with temporary rectangular integration near "
                   "e = 0, i = 0, e = 1 and hyperbolic asymptotes (l. 1024)")
    options = (
        Option("e_min", float, 1e-3, "1", low=0.0, description="integrate rectangular coordinates below this eccentricity"),
        Option("i_min", float, 0.01, "rad", low=0.0, description="... below this inclination (rad)"),
        Option("e_tol", float, 0.01, "1", low=0.0, description="... within this band about e = 1 (ETOL, Table III)"),
        Option("asymptote", float, 0.1, "rad", low=0.0,
               description="... within this angle of a hyperbola's asymptote (rad)"),
        Option("resume", float, 1e-3, "1", low=0.0,
               description="margin past the thresholds at which the elements are taken up again"),
    )
    cartesian = False
    supports_costates = False
    kernels = _ElementKernels
    event_names = ("integration mode (orbit elements / rectangular)",)
    # rectangular mode: Cowell's groups; element mode: e, the three angles, M, p, m apart
    error_groups = Cowell.error_groups
    element_error_groups = ((0, 1), (1, 3), (4, 1), (5, 1), (IM, 1))

    def __init__(self, e_min=1e-3, i_min=0.01, e_tol=0.01, asymptote=0.1, resume=1e-3):
        self.values = (e_min, i_min, e_tol, asymptote, resume)

    def parameters(self):
        return self.values

    def emit_rates(self, emit, indent: int, ref=None) -> None:  # ref: always given (cartesian = False)
        """Element rates in element mode (``ye`` is the integration state), Cowell's otherwise."""
        emit(f"if d[{D_MODE}] == 1:", indent)
        emit(f"{ref(element_rates)}(ye, y, ax, ay, az, p[{P_MU}], dy)", indent + 1)
        emit("else:", indent)
        emit(f"dy[{IR}] = y[{IV}]\ndy[{IR + 1}] = y[{IV + 1}]\ndy[{IR + 2}] = y[{IV + 2}]", indent + 1)
        emit(f"dy[{IV}] = ax\ndy[{IV + 1}] = ay\ndy[{IV + 2}] = az", indent + 1)
        emit(f"dy[{IM}] = eps * mdot\ndy[{IC}] = 0.0\ndy[{IMD}] = 0.0", indent)

    # the engine's hooks of a non-Cartesian formulation (workbench.engine.flight)
    def enter(self, t, y, p, d) -> None:
        """At a segment start (y Cartesian): integrate the elements where they are well defined."""
        d[D_MODE] = 0
        if self.margin(y, p[P_MU]) > 0.0:
            self.to_elements(y, p[P_MU])
            d[D_MODE] = 1

    def leave(self, t, y, p, d) -> None:
        """At a segment end: back to rectangular coordinates (in place)."""
        if d[D_MODE]:
            self.from_elements(y, p[P_MU])
            d[D_MODE] = 0

    def records_to_cartesian(self, t, Y, D, mu) -> None:
        """The records integrated in element mode, as Cartesian states (in place)."""
        for r in np.flatnonzero(D[:, D_MODE] == 1):
            self.from_elements(Y[r], mu[r])

    # the Python side of a mode switch (workbench.engine.flight)
    def margin(self, y, mu) -> float:
        e_min, i_min, e_tol, asym, _ = self.values
        return float(EL.margin(*map(float, y[:6]), mu, e_min, i_min, e_tol, asym))

    @staticmethod
    def to_elements(y, mu):
        y[:6] = EL.from_cartesian(*map(float, y[:6]), mu)

    @staticmethod
    def from_elements(y, mu):
        y[:6] = EL.to_cartesian(*map(float, y[:6]), mu)
