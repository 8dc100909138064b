"""Tabular thrust: MAESTRO's engine of thrust and flow tables (MOTORS and TABINT, KFMOD = 0;
CR-132910 l. 5132-5168, 8051-8099).

Between the table's times t_0 < t_1 < ... < t_{n-1} (seconds after ``ignition``, itself
seconds after the flight's start: MAESTRO's TIG) the thrust F and the flow rate w are
linear in time (TABINT's linear interpolation); before t_0 and after t_{n-1} (burnout,
TBO) both are zero. The acceleration is ``a = F(t) / m`` along the attitude (MAESTRO's
ATT: a fixed inertial unit vector, or here optionally the velocity or anti-velocity
direction), and the term burns its own propellant: ``m' = -w(t)``. The mass is therefore
``m0 - integral of w`` -- TABINT's trapezoidal integration of the flow table, exact for
the linear pieces -- and the integrators get it without error as long as no step straddles
a knot: ignition, every tabulated time and burnout are declared discontinuities, a
discrete segment index switched by a located event at each (TIMEC's discontinuity times,
l. 8365).

The table file has lines ``time_s thrust_N flow_kg_s`` (``#`` starts a comment), times
increasing from 0 or more. Block: [ignition, n, mode, ux, uy, uz] + times + thrusts + flows.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from workbench.kernels.layout import NY
from workbench.plugin import EV_SWITCH, EventDecl, ForceKernels, ForceTerm, Option, kernel

from . import attitude

HEAD = 6


def read_table(path):
    """(times s, thrusts N, flows kg/s) from lines ``time_s thrust_N flow_kg_s``; the
    message names the file and line."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the thrust table: {exc.strerror}") from None
    rows = []
    for k, line in enumerate(lines, 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        try:
            t, f, w = (float(x) for x in line.split())
        except ValueError:
            raise ValueError(f"{path}:{k}: expected 'time_s thrust_N flow_kg_s', got {line!r}") from None
        if not all(math.isfinite(x) for x in (t, f, w)) or t < 0 or f < 0 or w < 0:
            raise ValueError(f"{path}:{k}: time, thrust and flow must be finite and >= 0")
        if rows and t <= rows[-1][0]:
            raise ValueError(f"{path}:{k}: times must increase ({t} after {rows[-1][0]})")
        rows.append((t, f, w))
    if len(rows) < 2:
        raise ValueError(f"{path}: a thrust table needs at least two lines")
    a = np.array(rows)
    return a[:, 0], a[:, 1], a[:, 2]


@kernel
def _segment(t, p, o):
    """0 before ignition, k in 1..n-1 between knots k-1 and k, n after burnout."""
    n = int(p[o + 1])
    s = t - p[o]
    k = 0
    while k < n and s >= p[o + HEAD + k]:
        k += 1
    return k


@kernel
def table_values(t, k, p, o):
    """(thrust N, flow kg/s) on segment k at t: linear between the knots (TABINT)."""
    n = int(p[o + 1])
    if k <= 0 or k >= n:
        return 0.0, 0.0
    s = t - p[o]
    t0, t1 = p[o + HEAD + k - 1], p[o + HEAD + k]
    x = (s - t0) / (t1 - t0)
    f = p[o + HEAD + n + k - 1] + x * (p[o + HEAD + n + k] - p[o + HEAD + n + k - 1])
    w = p[o + HEAD + 2 * n + k - 1] + x * (p[o + HEAD + 2 * n + k] - p[o + HEAD + 2 * n + k - 1])
    return f, w


@kernel
def _direction(y, p, o):
    mode = int(p[o + 2])
    if mode == 0:
        return p[o + 3], p[o + 4], p[o + 5], 0.0
    vn = math.sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5])
    sgn = 1.0 if mode == 1 else -1.0
    return sgn * y[3] / vn, sgn * y[4] / vn, sgn * y[5] / vn, vn


@kernel
def acceleration(t, y, u, p, o, d, od):
    f, w = table_values(t, d[od], p, o)
    if f == 0.0:
        return 0.0, 0.0, 0.0
    ex, ey, ez, vn = _direction(y, p, o)
    k = f / y[6]
    return k * ex, k * ey, k * ez


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    f, w = table_values(t, d[od], p, o)
    if f == 0.0:
        return
    e = _direction(y, p, o)
    k = f / y[6]
    for i in range(3):
        J[i, 6] += -k * e[i] / y[6]
    if int(p[o + 2]) != 0:  # along +-V: d(V/|V|)/dV = (I - e e^T) / |V| (the sign squares out of e e^T)
        sgn = 1.0 if int(p[o + 2]) == 1 else -1.0
        for i in range(3):
            for j in range(3):
                J[i, 3 + j] += k * sgn * ((1.0 if i == j else 0.0) - e[i] * e[j]) / e[3]


@kernel
def mass_rate(t, y, p, o, d, od):
    return -table_values(t, d[od], p, o)[1]


@kernel
def knot(t, y, p, o, d, od, i):
    """> 0 once t has passed the current segment's end (ignition, a tabulated time,
    burnout). Flights run forward in time, so only the upper end is tested: a test of the
    lower end would read 0, not < 0, on the knot just crossed and fire again."""
    n = int(p[o + 1])
    k = d[od]
    if k >= n:
        return -1.0
    return t - p[o] - p[o + HEAD + k]


@kernel
def knot_gradient(t, y, p, o, d, od, i, g):
    """The knots are times: dg/dy = 0 (the state never moves a knot), dg/dt = +1 at the
    segment's upper end, where a forward flight leaves it."""
    for i in range(NY):
        g[i] = 0.0
    g[NY] = 1.0


@kernel
def next_segment(t, y, p, o, d, od, i):
    d[od] = _segment(t, p, o)
    return 0


@kernel
def initialize(t, y, p, o, d, od):
    d[od] = _segment(t, p, o)


class TabularThrust(ForceTerm):
    """MAESTRO's tabular engine: thrust and flow linear in time between tabulated points,
    along a fixed attitude (or +-V), burning its own propellant."""

    description = ("tabular thrust, MAESTRO MOTORS/TABINT (KFMOD 0): F(t) and flow w(t) linear between tabulated "
                   "times after ignition, a = F/m along the attitude, m' = -w; ignition, knots and burnout located")
    options = (
        Option("table", str, "", required=True, path=True,
               description="thrust table file, lines 'time_s thrust_N flow_kg_s' (times after ignition)"),
        Option("ignition", float, 0.0, "s", low=0.0, description="ignition time after the flight's start (TIG)"),
    ) + attitude.options("thrust")
    kernels = ForceKernels(acceleration, jacobian, depends=("r", "v", "m", "t"), mass_rate=mass_rate)
    category = "thrust"
    discrete = (0,)
    initialize = initialize

    def __init__(self, **options):
        super().__init__(**options)
        if not self.table:
            raise ValueError("tabular-thrust: table: a thrust table file is required")
        self.times, self.thrusts, self.flows = read_table(self.table)

    def parameters(self, values):
        return ([values["ignition"], float(len(self.times))] + attitude.block(values, "tabular-thrust")
                + list(self.times) + list(self.thrusts) + list(self.flows))

    def events(self):
        return (EventDecl("thrust table knot (ignition, tabulated time, burnout)", knot, EV_SWITCH, next_segment,
                          gradient=knot_gradient, tag="thrust-table"),)

    def burn(self):
        """(times s after ignition, thrust N, flow kg/s) of the table, for checks and reports."""
        return self.times.copy(), self.thrusts.copy(), self.flows.copy()
