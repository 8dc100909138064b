"""Drag with a tabulated, log-log interpolated density (MAESTRO's DRAG and ATMO,
CR-132910 l. 3180-3221, 1770-1800).

DRAG: ``a = -(1/2) rho |V_r| V_r B`` with B the "drag-area-mass coefficient" C_D A/m, fixed
at 0.03 m^2/kg in MAESTRO (its factor 1e6 is exactly the unit conversion for B in m^2/kg
with rho in g/cm^3 and V in km/s, inventory sec. 3.6), V_r = V - omega x R the velocity
relative to an atmosphere turning at ``omega`` about the z axis (0: MAESTRO's inertial V).

ATMO: between the table's altitudes h_{k-1} <= h <= h_k,
``rho = exp[ln rho_{k-1} + s (ln h - ln h_{k-1})]``, ``s = (ln rho_k - ln rho_{k-1}) /
(ln h_k - ln h_{k-1})``; below the first altitude the first segment is extended, above
the last the density is zero (MAESTRO's tables end below 50 000 km). MAESTRO's tables are
not printed: the default is the 1962 U.S. Standard Atmosphere (the project's
:mod:`workbench.kernels.atmosphere1962`) tabulated at 10, 25, 50, 75, 100 km and every
50 km to 700 km; ``table`` reads a file of lines ``altitude_m density_kg_m3``.

The density is continuous but its slope jumps at every tabulated altitude: the segment is
a discrete state switched by a located event at each crossing (the declared
discontinuities), so that the high-order integrators never step across a kink.

Block: [B, omega, R_b, n, 0, 0] + ln h_k (n) + ln rho_k (n).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from workbench.kernels.atmosphere1962 import atmosphere as us1962
from workbench.plugin import EV_SWITCH, EventDecl, ForceKernels, ForceTerm, Option, kernel

HEAD = 6
DEFAULT_ALTITUDES = (10e3, 25e3, 50e3, 75e3, 100e3) + tuple(k * 50e3 for k in range(3, 15))


def default_table():
    """(altitudes m, densities kg/m^3) of the 1962 Standard Atmosphere at DEFAULT_ALTITUDES."""
    return np.array(DEFAULT_ALTITUDES), np.array([us1962(h)[2] for h in DEFAULT_ALTITUDES])


def read_table(path):
    """A density table from lines ``altitude_m density_kg_m3``: increasing altitudes > 0,
    densities > 0; the message names the file and line."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the density table: {exc.strerror}") from None
    hs, rs = [], []
    for k, line in enumerate(lines, 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        try:
            h, r = (float(x) for x in line.split())
        except ValueError:
            raise ValueError(f"{path}:{k}: expected 'altitude_m density_kg_m3', got {line!r}") from None
        if not (h > 0 and r > 0 and math.isfinite(h) and math.isfinite(r)):
            raise ValueError(f"{path}:{k}: altitude and density must be finite and > 0")
        if hs and h <= hs[-1]:
            raise ValueError(f"{path}:{k}: altitudes must increase ({h} after {hs[-1]})")
        hs.append(h)
        rs.append(r)
    if len(hs) < 2:
        raise ValueError(f"{path}: a density table needs at least two lines")
    return np.array(hs), np.array(rs)


@kernel
def _altitude(y, p, o):
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    return r, max(r - p[o + 2], 1.0)


@kernel
def density(h, k, p, o):
    """(rho, d rho/dh) on segment k (1..n-1 between nodes k-1 and k; 0 below; n above)."""
    n = int(p[o + 3])
    if k >= n:
        return 0.0, 0.0
    j = max(k, 1)
    lh0, lh1 = p[o + HEAD + j - 1], p[o + HEAD + j]
    lr0, lr1 = p[o + HEAD + n + j - 1], p[o + HEAD + n + j]
    s = (lr1 - lr0) / (lh1 - lh0)
    rho = math.exp(lr0 + s * (math.log(h) - lh0))
    return rho, rho * s / h


@kernel
def _relative(y, p, o):
    w = p[o + 1]
    return y[3] + w * y[1], y[4] - w * y[0], y[5]


@kernel
def acceleration(t, y, u, p, o, d, od):
    r, h = _altitude(y, p, o)
    rho, drho = density(h, d[od], p, o)
    if rho == 0.0:
        return 0.0, 0.0, 0.0
    vx, vy, vz = _relative(y, p, o)
    k = -0.5 * rho * p[o] * math.sqrt(vx * vx + vy * vy + vz * vz)
    return k * vx, k * vy, k * vz


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    r, h = _altitude(y, p, o)
    rho, drho = density(h, d[od], p, o)
    if rho == 0.0:
        return
    B, w = p[o], p[o + 1]
    V = _relative(y, p, o)
    vn = math.sqrt(V[0] * V[0] + V[1] * V[1] + V[2] * V[2])
    # da/dV_r = -(1/2) rho B (|V_r| I + V_r V_r^T / |V_r|); dV_r/dR = -[omega x] (only x, y)
    G = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            G[i, j] = -0.5 * rho * B * ((vn if i == j else 0.0) + V[i] * V[j] / vn)
    for i in range(3):
        for j in range(3):
            J[i, 3 + j] += G[i, j]
        # through rho(h): da/dR_j = -(1/2) B |V_r| V_r,i drho/dh R_j / r
        for j in range(3):
            J[i, j] += -0.5 * B * vn * V[i] * drho * y[j] / r
        J[i, 0] += -G[i, 1] * w  # d V_r,y / dx = -w
        J[i, 1] += G[i, 0] * w  # d V_r,x / dy = +w


@kernel
def segment_event(t, y, p, o, d, od, i):
    """> 0 when the altitude has left the current segment [h_{k-1}, h_k]."""
    n = int(p[o + 3])
    k = d[od]
    lh = math.log(_altitude(y, p, o)[1])
    lo = p[o + HEAD + k - 1] if k >= 1 else -1e300
    hi = p[o + HEAD + k] if k < n else 1e300
    return max(lo - lh, lh - hi)


@kernel
def _segment_of(h, p, o):
    n = int(p[o + 3])
    lh = math.log(h)
    k = 0
    while k < n and lh > p[o + HEAD + k]:
        k += 1
    return k


@kernel
def segment_action(t, y, p, o, d, od, i):
    """At a tabulated altitude: the next segment in the direction of the radial motion."""
    rdot = y[0] * y[3] + y[1] * y[4] + y[2] * y[5]
    n = int(p[o + 3])
    d[od] = min(n, d[od] + 1) if rdot > 0.0 else max(0, d[od] - 1)
    return 0


@kernel
def initialize(t, y, p, o, d, od):
    d[od] = _segment_of(_altitude(y, p, o)[1], p, o)


class TabulatedDrag(ForceTerm):
    """MAESTRO's drag: -(1/2) rho |V_r| V_r C_D A/m with a log-log interpolated density table."""

    description = ("drag, MAESTRO DRAG/ATMO: -(1/2) rho |V_r| V_r B, rho log-log interpolated in an altitude "
                   "table (default the 1962 Standard Atmosphere), the table's kinks located as events")
    options = (
        Option("ballistic", float, 0.03, "m^2/kg", low=0.0, description="drag-area-mass coefficient C_D A/m "
               "(MAESTRO's fixed .03)"),
        Option("omega", float, 0.0, "rad/s", description="rotation rate of the atmosphere about z (0: MAESTRO's "
               "inertial velocity)"),
        Option("radius", float, None, "m", low=0.0, description="radius the altitudes count from; default the "
               "central body's"),
        Option("table", str, "", path=True, description="density table file, "
               "lines 'altitude_m density_kg_m3' (default the "
               "1962 Standard Atmosphere, 10-700 km)"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r", "v"))
    category = "surface"
    discrete = (0,)
    initialize = initialize

    def __init__(self, **options):
        super().__init__(**options)
        self.altitudes, self.densities = read_table(self.table) if self.table else default_table()

    def parameters(self, values):
        rb = values["radius"] if values["radius"] is not None else -1.0
        return ([values["ballistic"], values["omega"], rb, float(len(self.altitudes)), 0.0, 0.0]
                + [math.log(h) for h in self.altitudes] + [math.log(r) for r in self.densities])

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        radius = self.radius
        if radius is None:
            from workbench.constants import BODIES

            radius = BODIES[ctx.case.central_body][2]

        def pack(inputs, y0):
            block = self.parameters(self.option_values(inputs, label))
            if block[2] < 0:
                block[2] = radius
            return block

        c.pack = pack
        c.events = (EventDecl("density table altitude", segment_event, EV_SWITCH, segment_action, tag="drag"),)
        return c
