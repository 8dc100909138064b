"""Specified thrust angles: a constant angle, the ALFCOE table alpha(t), and the optimal
choice among a set of fixed angles (TN D-7543, eqs. (41)-(44), (50)-(52)).

The thrust direction of eq. (43) is ``T = cos a V_r/|V_r| + sin a sin b H/|H| +
sin a cos b B/|B|`` with ``H = R x V_r``, ``B = V_r x H`` and V_r the velocity relative to
the atmosphere rotating at the header's omega (eq. (34)); with ``alpha_c`` the angle is
measured from the local horizontal, alpha = alpha_c - gamma (eq. (44)). In 2-D this is
eq. (52): psi = pi/2 + theta - (alpha + gamma).

Parameter blocks (SI, radians):

* constant: ``[alpha, beta, alpha_c flag]``;
* table (ALFCOE, eq. (41)): ``[beta, alpha_c flag, n, t_1, a10, a11, a12, t_2, ..., t_(n+1)]``
  with ``alpha = a10 + a11 t + a12 t^2`` on (t_i, t_(i+1)), t from departure; the piece in
  use is the discrete slot, advanced by a located time event at each t_i;
* fixed set (ALF, eqs. (50)-(52)): ``[beta, alpha_c flag, n, alpha_1..alpha_5]``; discrete
  ``[engine, active angle]``. The angle in use maximises Lambda . T_i (eq. (50)); a change
  of the best angle is a located event, and so is kappa = 0 with coast arcs. The adjoint
  equations are those of the composed Hamiltonian with the thrust along the chosen T_i.

The direction Jacobian dT/d(R, V) is left to the engine's compiled central differences.
"""

from __future__ import annotations

import math

from workbench.kernels.layout import ILV, IR, IV
from workbench.plugin import EV_SWITCH, ControlKernels, Contribution, EventDecl, P_OMEGA, kernel

from . import primer

TABLE_WORDS = 49  # t_1, (a10, a11, a12)_1, ..., t_13: at most 12 intervals, as the Mach tables
MAX_FIXED = 5


@kernel
def angle_direction(y, p, alpha, beta, from_horizontal):
    """T of eq. (43) for the thrust angle ``alpha`` (rad) from V_r, or from the local
    horizontal (eq. (44)); out-of-plane angle ``beta``."""
    rx, ry, rz = y[IR], y[IR + 1], y[IR + 2]
    om = p[P_OMEGA]
    vx, vy, vz = y[IV] + om * ry, y[IV + 1] - om * rx, y[IV + 2]
    hx, hy, hz = ry * vz - rz * vy, rz * vx - rx * vz, rx * vy - ry * vx
    bx, by, bz = vy * hz - vz * hy, vz * hx - vx * hz, vx * hy - vy * hx
    vn = math.sqrt(vx * vx + vy * vy + vz * vz)
    hn = math.sqrt(hx * hx + hy * hy + hz * hz)
    bn = math.sqrt(bx * bx + by * by + bz * bz)
    if from_horizontal:
        r = math.sqrt(rx * rx + ry * ry + rz * rz)
        gamma = math.asin(min(1.0, max(-1.0, (rx * vx + ry * vy + rz * vz) / (r * vn))))
        alpha = alpha - gamma
    ca, sa = math.cos(alpha), math.sin(alpha)
    sb, cb = math.sin(beta), math.cos(beta)
    return (ca * vx / vn + sa * sb * hx / hn + sa * cb * bx / bn,
            ca * vy / vn + sa * sb * hy / hn + sa * cb * by / bn,
            ca * vz / vn + sa * sb * hz / hn + sa * cb * bz / bn)


# --- constant angles ---------------------------------------------------------------------
@kernel
def constant_direction(t, y, p, o, d, od):
    return angle_direction(y, p, p[o], p[o + 1], p[o + 2] != 0.0)


# --- the ALFCOE table, eq. (41) --------------------------------------------------------
@kernel
def table_alpha(t, p, o, piece):
    k = o + 4 + 4 * piece
    return p[k] + t * (p[k + 1] + t * p[k + 2])


@kernel
def table_direction(t, y, p, o, d, od):
    return angle_direction(y, p, table_alpha(t, p, o, d[od]), p[o], p[o + 1] != 0.0)


@kernel
def table_break(t, y, p, o, d, od, i):
    """t - t_(i+1), the start of the next piece (> 0 once it is due); -1 on the last piece."""
    piece = d[od]
    if piece >= int(p[o + 2]) - 1:
        return -1.0
    return t - p[o + 3 + 4 * (piece + 1)]


@kernel
def next_piece(t, y, p, o, d, od, i):
    d[od] += 1
    return 0


@kernel
def table_initialize(t, y, p, o, d, od):
    n = int(p[o + 2])
    i = 0
    while i < n - 1 and t >= p[o + 3 + 4 * (i + 1)]:
        i += 1
    d[od] = i


# --- a set of fixed angles, eqs. (50)-(52) ----------------------------------------------
@kernel
def fixed_score(y, p, o, i):
    """Lambda . T_i for fixed angle i of the set (kg s/m), eq. (50)."""
    tx, ty, tz = angle_direction(y, p, p[o + 3 + i], p[o], p[o + 1] != 0.0)
    return y[ILV] * tx + y[ILV + 1] * ty + y[ILV + 2] * tz


@kernel
def best_fixed(y, p, o):
    best = 0
    score = fixed_score(y, p, o, 0)
    for i in range(1, int(p[o + 2])):
        s = fixed_score(y, p, o, i)
        if s > score:
            best, score = i, s
    return best


@kernel
def fixed_direction(t, y, p, o, d, od):
    return angle_direction(y, p, p[o + 3 + d[od + 1]], p[o], p[o + 1] != 0.0)


@kernel
def fixed_better(t, y, p, o, d, od, i):
    """Lambda . T_i - Lambda . T_active: > 0 when angle i beats the one in use."""
    if i >= int(p[o + 2]):
        return -1.0
    return fixed_score(y, p, o, i) - fixed_score(y, p, o, d[od + 1])


@kernel
def take_fixed(t, y, p, o, d, od, i):
    d[od + 1] = i
    return 0


@kernel
def fixed_switching(t, y, p, o, d, od, i):
    return primer.switching(t, y, p, o, d, od, i)


@kernel
def fixed_initialize(t, y, p, o, d, od):
    d[od] = primer.engine_from_kappa(y)
    d[od + 1] = best_fixed(y, p, o)


@kernel
def fixed_initialize_always_on(t, y, p, o, d, od):
    d[od] = 1
    d[od + 1] = best_fixed(y, p, o)


def _flag(stage) -> float:
    return 1.0 if stage.alpha_reference == "circumferential" else 0.0


class ConstantAngles:
    """Specified thrust angles alpha, beta (eqs. (42)-(44)), constant over the stage."""

    description = "specified constant thrust angles, eqs. (42)-(44) (from V_r, or alpha_c of eq. (44))"
    options = ()

    def contribute(self, ctx, label=""):
        st = ctx.stage
        values = (st.alpha, st.beta, _flag(st))
        return Contribution("control", "specified", ControlKernels(constant_direction, depends=("r", "v")),
                            size=3, pack=lambda inputs, y0: values)


class AngleTable:
    """The ALFCOE thrust-angle program alpha(t) = a10 + a11 t + a12 t^2 by pieces, eq. (41)."""

    description = "specified thrust-angle table alpha(t), eq. (41) (ALFCOE)"
    options = ()

    def contribute(self, ctx, label=""):
        st = ctx.stage
        words = tuple(st.alpha_table)
        n = (len(words) - 1) // 4
        values = (st.beta, _flag(st), float(n)) + words + (0.0,) * (TABLE_WORDS - len(words))
        ev = EventDecl("thrust-angle table break", table_break, EV_SWITCH, next_piece, tag="table-break")
        return Contribution("control", "alfcoe", ControlKernels(table_direction, depends=("r", "v")),
                            size=len(values), pack=lambda inputs, y0: values, discrete=(0,), events=(ev,),
                            initialize=table_initialize)


class FixedAngles:
    """Optimal choice among fixed thrust angles (ALF, eqs. (50)-(52)), with coast arcs by
    the switching function when the stage allows them."""

    description = "the best of a set of fixed thrust angles, eqs. (50)-(52) (ALF), with kappa switching"
    options = ()

    def contribute(self, ctx, label=""):
        st = ctx.stage
        angles = tuple(st.fixed_angles)
        values = (st.beta, _flag(st), float(len(angles))) + angles + (0.0,) * (MAX_FIXED - len(angles))
        coast = bool(st.coast)
        events = tuple(EventDecl(f"fixed angle {i + 1} becomes the best", fixed_better, EV_SWITCH, take_fixed,
                                 index=i, tag="fixed-angle") for i in range(len(angles)))
        if coast:
            events += (EventDecl("engine switch (kappa = 0)", fixed_switching, EV_SWITCH, primer.toggle_engine,
                                 primer.switching_gradient, tag="engine-switch"),)
        kernels = ControlKernels(fixed_direction, depends=("r", "v"), engine_slot=0 if coast else None,
                                 costates=True)
        return Contribution("control", "fixed-angles", kernels, size=len(values),
                            pack=lambda inputs, y0: values, discrete=(1, 0), events=events,
                            initialize=fixed_initialize if coast else fixed_initialize_always_on,
                            flags=(coast, len(angles)))
