"""Encke's method with rectification as a formulation of the engine (MAESTRO's METH 2,
CR-132910 l. 3309-3335; inventory 3.8).

The state block's R, V slots hold the deviation xi, xi' from a two-body reference conic;
the conic itself (its epoch t_ref and its state R0, V0 there) rides in seven slots of the
block that a trajectory without optimal steering leaves unused (the adjoint slots
Lambda, Lambda_r, lambda_m, whose rates the engine sets to zero without costates), so a
rectification is a pure jump of the state:

    R = R_ref(t) + xi,   R_ref(t) = kepler(R0, V0, t - t_ref),
    xi'' = a(R, V) + mu R_ref / |R_ref|^3

(the total acceleration of the case's force terms less the reference's; in double
precision the difference needs no f(q) series, l. 3318). Rectification (l. 3333) is an
event of the ``formulation-reset`` kind (see :mod:`workbench.plugin`): it fires where
|xi|^2 / |R_ref|^2 reaches ``rect`` (MAESTRO: 0.001; the printed |X|^2 read as |R_ref|^2),
and its action makes the current state the new reference (xi = 0), inside the compiled
integrator. Any integrator plugin flies it; the records are Cartesian.

The same equations run in the library loop of :mod:`workbench.kernels.propagators`
(``workbench.propagation.encke``) that scripts and the method table use.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.kernels import conic
from workbench.kernels.jit import njit
from workbench.kernels.layout import IC, ILV, IM, IMD, IR, IV, NY, P_MU
from workbench.options import Option
from workbench.plugin import kernel

REF = ILV  # t_ref at REF, R0 at REF+1..REF+3, V0 at REF+4..REF+6 (the adjoint slots 7-13)


@kernel
def to_cartesian(t, ye, y, p, o, d):
    """The Cartesian state of the integration state: R, V = the reference conic at t plus
    the deviation; the reference's slots read as zero (no adjoints)."""
    ref = conic.kepler(p[P_MU], ye[REF + 1], ye[REF + 2], ye[REF + 3], ye[REF + 4], ye[REF + 5], ye[REF + 6],
                       t - ye[REF])
    for i in range(NY):
        y[i] = ye[i]
    for i in range(6):
        y[i] = ref[i] + ye[i]
    for i in range(REF, REF + 7):
        y[i] = 0.0


@kernel
def deviation_rates(ye, y, ax, ay, az, mu, dy):
    """(xi', xi'') from the total acceleration; R_ref = R - xi (rounding of order eps |R|)."""
    rx, ry, rz = y[0] - ye[0], y[1] - ye[1], y[2] - ye[2]
    r2 = rx * rx + ry * ry + rz * rz
    k = mu / (r2 * math.sqrt(r2))
    dy[0], dy[1], dy[2] = ye[3], ye[4], ye[5]
    dy[3], dy[4], dy[5] = ax + k * rx, ay + k * ry, az + k * rz


@kernel
def reset_event(t, ye, y, p, o, d):
    """> 0 once |xi|^2 / |R_ref|^2 exceeds the rectification threshold p[o] (l. 3333)."""
    rx, ry, rz = y[0] - ye[0], y[1] - ye[1], y[2] - ye[2]
    return (ye[0] * ye[0] + ye[1] * ye[1] + ye[2] * ye[2]) / (rx * rx + ry * ry + rz * rz) - p[o]


@kernel
def reset(t, ye, y, p, o, d):
    """Rectification: the current total state becomes the reference at t, xi = 0. Returns 0
    (the flight goes on)."""
    ye[REF] = t
    for i in range(6):
        ye[REF + 1 + i] = y[i]
        ye[i] = 0.0
    return 0


@njit(cache=True)
def _records_to_cartesian(t, Y, mu):
    out = np.empty(NY)
    for r in range(t.shape[0]):
        ye = Y[r]
        if ye[REF + 1] == 0.0 and ye[REF + 2] == 0.0 and ye[REF + 3] == 0.0:
            continue  # no reference: a Cartesian record (a lift-off)
        ref = conic.kepler(mu[r], ye[REF + 1], ye[REF + 2], ye[REF + 3], ye[REF + 4], ye[REF + 5], ye[REF + 6],
                           t[r] - ye[REF])
        for i in range(6):
            out[i] = ref[i] + ye[i]
        for i in range(6):
            ye[i] = out[i]
        for i in range(REF, REF + 7):
            ye[i] = 0.0


class _Kernels:
    to_cartesian = to_cartesian
    rates = deviation_rates
    reset_event = reset_event
    reset = reset


#: the rectification threshold, for Encke and the method table's Encke rows
RECT = Option("rect", float, 1e-3, low=1e-12, high=1.0,
              description="rectify where |xi|^2/|R_ref|^2 exceeds this (MAESTRO: 0.001, l. 3333)")


class Encke:
    """Encke's method with rectification (METH 2): the deviation from an osculating
    two-body conic is integrated, and the conic is renewed where the deviation grows past
    ``rect`` (|xi|^2/|R_ref|^2). Needs no optimal steering (the reference lives in the
    adjoint slots); any force terms, any integrator, the case's events."""

    description = ("Encke with rectification (MAESTRO METH 2): the deviation from a two-body conic, "
                   "rectified where |xi|^2/|R_ref|^2 > rect (l. 3309-3335)")
    options = (
        RECT,
    )
    cartesian = False
    supports_costates = False
    kernels = _Kernels
    reset_event_name = "Encke rectification"
    # the deviation's position and velocity (absolute: xi starts at zero, so the test is set by atol), mass
    error_groups = ((IR, 3), (IV, 3), (IM, 1))

    def __init__(self, rect=1e-3):
        self.rect = rect

    def parameters(self):
        return (self.rect,)

    def emit_rates(self, emit, indent: int, ref=None) -> None:
        emit(f"{ref(deviation_rates)}(ye, y, ax, ay, az, p[{P_MU}], dy)", indent)
        emit(f"dy[{IM}] = eps * mdot\ndy[{IC}] = 0.0\ndy[{IMD}] = 0.0", indent)

    # the engine's hooks of a non-Cartesian formulation (workbench.engine.flight)
    @staticmethod
    def enter(t, y, p, d) -> None:
        """At a segment start (y Cartesian, in place): the reference is the state at t, xi = 0."""
        y[REF] = t
        y[REF + 1:REF + 7] = y[IR:IR + 6]
        y[IR:IR + 6] = 0.0

    @staticmethod
    def leave(t, y, p, d) -> None:
        """At a segment end: the total Cartesian state (in place)."""
        row = np.ascontiguousarray(y[:NY]).reshape(1, NY).copy()
        _records_to_cartesian(np.array([float(t)]), row, np.array([float(p[P_MU])]))
        y[:NY] = row[0]

    @staticmethod
    def records_to_cartesian(t, Y, D, mu) -> None:
        _records_to_cartesian(np.ascontiguousarray(t), Y, np.ascontiguousarray(mu, dtype=float))

