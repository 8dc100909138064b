"""MAESTRO's method table (TMETH/KMETH, CR-132910 l. 995-999; inventory 3.8) as a
formulation of the engine: the propagation method changes at given times, with the
state carried over continuously (TIMEC's conversion of the integration variables, l. 8379).

A case writes the rows in order, each but the last with the time its method ends::

    formulation:
      use: method-table
      table: [cowell until 10 d, encke until 20 d, elements]

Rows name ``cowell`` (METH 1), ``encke`` (METH 2, with the rectification threshold ``rect``)
or ``elements`` (METH 7's p, e cos w, e sin w, u, i, Omega). The switches are events of the
``formulation-reset`` kind (:mod:`workbench.plugin`), located exactly at the table times;
their compiled action converts the integration state through the Cartesian one (so the
position and velocity are continuous) and moves the row on. Encke's rectification is the
same event, for an Encke row (the larger of the two conditions is the event function, so the
first one due fires). The kernels are Encke's (:mod:`.encke`) and the element equations'
(:mod:`.element_sets`); any integrator flies the table, the records are Cartesian.

The step control measures the current row's vectors: a switch to or from ``elements`` ends
the integrator's segment so that the engine restarts it with the new groups (the integrator's
``atol`` applies to the elements there, see :mod:`.element_sets`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.kernels import conic
from workbench.kernels import propagators as K
from workbench.kernels.jit import njit
from workbench.kernels.layout import D_MODE, IC, IM, IMD, IR, IV, NY, P_MU
from workbench.options import Option
from workbench.plugin import kernel
from workbench.units import UnitError, parse_value

from . import element_sets as ES
from . import encke as EN

METHODS = ("cowell", "encke", "elements")  # row codes 0, 1, 2
COWELL, ENCKE, ELEMENTS = 0, 1, 2

# the parameter block at o: rect, n rows, the n - 1 switch times, the n row codes
#   p[o] = rect, p[o + 1] = n, p[o + 2 + k] = end of row k (k < n - 1), p[o + 1 + n + k] = code of row k;
#   d[D_MODE] = the current row + 1 (0: the state is Cartesian, outside a segment)


@njit(cache=True)
def _code(p, o, d):
    """The current row's method (d[D_MODE] is the row + 1; 0 outside a segment)."""
    return int(p[o + 1 + int(p[o + 1]) + d[D_MODE] - 1])


@kernel
def to_cartesian(t, ye, y, p, o, d):
    """The Cartesian state of the current row's integration state."""
    c = _code(p, o, d)
    if c == ENCKE:
        EN.to_cartesian(t, ye, y, p, o, d)
    elif c == ELEMENTS:
        ES._u_cartesian(t, ye, y, p, o, d)
    else:
        for i in range(NY):
            y[i] = ye[i]


@kernel
def rates(ye, y, ax, ay, az, p, o, d, dy):
    """The current row's rates from the total acceleration."""
    c = _code(p, o, d)
    if c == ENCKE:
        EN.deviation_rates(ye, y, ax, ay, az, p[P_MU], dy)
    elif c == ELEMENTS:
        ES._u_rates(ye, y, ax, ay, az, p[P_MU], dy)
    else:
        dy[0], dy[1], dy[2] = y[3], y[4], y[5]
        dy[3], dy[4], dy[5] = ax, ay, az


@njit(cache=True)
def _switch_value(t, p, o, d):
    """t - the current row's end (-1 on the last row: no switch left)."""
    k = d[D_MODE] - 1
    if k >= int(p[o + 1]) - 1:
        return -1.0
    return t - p[o + 2 + k]


@kernel
def reset_event(t, ye, y, p, o, d):
    """> 0 once the row's end is passed, or (an Encke row) the deviation is due for a
    rectification."""
    g = _switch_value(t, p, o, d)
    if _code(p, o, d) == ENCKE:
        g = max(g, EN.reset_event(t, ye, y, p, o, d))
    return g


@njit(cache=True)
def _from_cartesian(code, t, y, mu, out):
    """The integration state of a row of ``code`` from the Cartesian state y (the rest copied)."""
    for i in range(NY):
        out[i] = y[i]
    if code == ENCKE:
        out[EN.REF] = t
        for i in range(6):
            out[EN.REF + 1 + i] = y[i]
            out[i] = 0.0
    elif code == ELEMENTS:
        s = K.u_set_from_cartesian(mu, y[0], y[1], y[2], y[3], y[4], y[5])
        for i in range(6):
            out[i] = s[i]


@kernel
def reset(t, ye, y, p, o, d):
    """A switch (the next row's variables from the Cartesian state y, the row moved on; 1 if
    the error test's groups change, so the engine restarts the segment) or a rectification."""
    c = _code(p, o, d)
    g_rect = EN.reset_event(t, ye, y, p, o, d) if c == ENCKE else -np.inf
    if _switch_value(t, p, o, d) >= g_rect:
        d[D_MODE] += 1
        new = _code(p, o, d)
        _from_cartesian(new, t, y, p[P_MU], ye)
        return 1 if (new == ELEMENTS) != (c == ELEMENTS) else 0
    return EN.reset(t, ye, y, p, o, d)


@njit(cache=True)
def _rows_to_cartesian(t, Y, D, mu, p_codes):
    y = np.empty(NY)
    for r in range(Y.shape[0]):
        if D[r, D_MODE] == 0:  # a Cartesian record (a lift-off)
            continue
        c = p_codes[D[r, D_MODE] - 1]
        if c == COWELL:
            continue
        if c == ENCKE:
            ref = conic.kepler(mu[r], Y[r, EN.REF + 1], Y[r, EN.REF + 2], Y[r, EN.REF + 3], Y[r, EN.REF + 4],
                               Y[r, EN.REF + 5], Y[r, EN.REF + 6], t[r] - Y[r, EN.REF])
            for i in range(6):
                y[i] = ref[i] + Y[r, i]
            for i in range(EN.REF, EN.REF + 7):
                Y[r, i] = 0.0
        else:
            s = K.u_set_to_cartesian(mu[r], Y[r, 0], Y[r, 1], Y[r, 2], Y[r, 3], Y[r, 4], Y[r, 5])
            for i in range(6):
                y[i] = s[i]
        for i in range(6):
            Y[r, i] = y[i]


class _Kernels:
    to_cartesian = to_cartesian
    reset_event = reset_event
    reset = reset


@dataclass(frozen=True)
class TableOption(Option):
    """The table's rows: ``<method> until <time>`` but the last, ``<method>``."""

    def convert(self, raw):
        if not isinstance(raw, (list, tuple)) or not raw:
            raise ValueError(f"expected a list of rows '<method> until <time>' and a last '<method>', got {raw!r}")
        rows, last_t = [], -np.inf
        for j, row in enumerate(raw):
            if not isinstance(row, str):
                raise ValueError(f"row {j + 1}: expected text such as 'encke until 10 d', got {row!r}")
            words = row.split(None, 2)
            method = words[0] if words else ""
            if method not in METHODS:
                raise ValueError(f"row {j + 1}: unknown method {method!r} (valid: {', '.join(METHODS)})")
            final = j == len(raw) - 1
            if final:
                if len(words) > 1:
                    raise ValueError(f"row {j + 1}: the last row runs to the stage's end: write just {method!r}")
                rows.append((method, np.inf))
                continue
            if len(words) != 3 or words[1] != "until":
                raise ValueError(f"row {j + 1}: expected '{method} until <time>', got {row!r}")
            try:
                t = parse_value(words[2], "s")
            except UnitError as exc:
                raise ValueError(f"row {j + 1}: {exc}") from None
            if not t > last_t:
                raise ValueError(f"row {j + 1}: the times must increase ({words[2]} after {last_t:g} s)")
            rows.append((method, float(t)))
            last_t = t
        return tuple(rows)


class MethodTable:
    """MAESTRO's method table: Cowell, Encke and the element equations by time, with the
    state continuous at every switch."""

    description = ("MAESTRO's method table (TMETH/KMETH, l. 995-999): cowell, encke and elements rows by time, "
                   "the state converted continuously at each switch")
    options = (
        TableOption("table", list, (("cowell", np.inf),), required=True,
                    description="rows '<method> until <time>' (times from departure) and a last '<method>'; "
                                f"methods {', '.join(METHODS)}"),
        EN.RECT,
    )
    cartesian = False
    supports_costates = False
    kernels = _Kernels
    reset_event_name = "method table switch or Encke rectification"
    error_groups = ((IR, 3), (IV, 3), (IM, 1))

    def __init__(self, table=(("cowell", np.inf),), rect=1e-3):
        self.table = tuple(table)
        self.rect = rect
        self.codes = np.array([METHODS.index(m) for m, _ in self.table], dtype=np.int64)
        self.ends = [t for _, t in self.table[:-1]]

    def parameters(self):
        return (self.rect, float(len(self.table)), *self.ends, *map(float, self.codes))

    def emit_rates(self, emit, indent: int, ref=None) -> None:
        emit(f"{ref(rates)}(ye, y, ax, ay, az, p, fo, d, dy)", indent)
        emit(f"dy[{IM}] = eps * mdot\ndy[{IC}] = 0.0\ndy[{IMD}] = 0.0", indent)

    def groups_for(self, d):
        """The error test's groups of the current row (None: the structure's)."""
        k = int(d[D_MODE]) - 1
        return ES.ElementSets.error_groups if k >= 0 and self.codes[k] == ELEMENTS else None

    # the engine's hooks of a non-Cartesian formulation (workbench.engine.flight)
    def enter(self, t, y, p, d) -> None:
        """At a segment start: the row of time t, its variables from the Cartesian state."""
        k = int(np.searchsorted(np.array(self.ends), t, side="right"))
        d[D_MODE] = k + 1
        out = np.empty(NY)
        _from_cartesian(int(self.codes[k]), float(t), np.ascontiguousarray(y[:NY]), float(p[P_MU]), out)
        y[:NY] = out

    def leave(self, t, y, p, d) -> None:
        row = np.ascontiguousarray(y[:NY]).reshape(1, NY).copy()
        _rows_to_cartesian(np.array([float(t)]), row, d.reshape(1, -1).copy(), np.array([float(p[P_MU])]),
                           self.codes)
        y[:NY] = row[0]
        d[D_MODE] = 0

    def records_to_cartesian(self, t, Y, D, mu) -> None:
        _rows_to_cartesian(np.ascontiguousarray(t), Y, np.ascontiguousarray(D), np.ascontiguousarray(mu, dtype=float),
                           self.codes)
