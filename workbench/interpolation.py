"""States between the records of a flight by Hermite interpolation on back values
(MAESTRO's INTERP and UPDATE, CR-132910 l. 3863-3954, 9046-9078; the kernel is
:mod:`workbench.kernels.hermite`).

For a time t inside the step [t_i, t_{i+1}] the nodes are the step's two ends and, with
``points`` > 2, the records on either side of it (MAESTRO, interpolating during the flight,
has only back values; a finished flight has the records after t too, and a centred window
keeps the nodes about t: a window of back values only reaches far from t where the steps
grow, e.g. out of a start of short steps), with the position, the velocity and the
acceleration (the stage's right-hand side at the record) at each; the position is the
confluent Hermite polynomial of degree 3 points - 1, the velocity its derivative. The nodes
never reach across a located event, a stage end or an origin shift (a jump or a kink of the
state there). Accuracy, measured in tests/engine/test_hermite_output.py: on a low Earth
orbit with steps of about 100 s (DOP853, rtol 1e-13) two points are within 2.4e-4 m of the
conic, three to five points within the integration's own 1.0e-5 m; against integrated
print states three points are within 1.1e-7 m (LEO) and 1.4e-4 m (the lunar L1 orbit).
"""

from __future__ import annotations

import numpy as np

from .kernels import hermite as H
from .kernels.layout import IR, IV, NY, REC_EVENT


def pieces(flight) -> list[tuple[np.ndarray, np.ndarray]]:
    """The smooth pieces of a flight: for each, the record indices and, per record, the
    record whose discrete state its acceleration takes. A piece ends at a stage end, an
    origin shift and a located event; the event's record also starts the next piece
    (unless a record at its time does: the restart after an impulse or a shift), with its
    own discrete state there and the one before the event in the piece it ends."""
    t = np.asarray(flight.t, dtype=float)
    event = np.asarray(flight.kind) == REC_EVENT
    seg = np.asarray(flight.param_of) if flight.param_of is not None else np.asarray(flight.stage_of)
    n = len(t)
    cut = np.zeros(n, dtype=bool)  # a piece starts at record i
    cut[0] = True
    cut[1:] = (seg[1:] != seg[:-1]) | event[:-1] | (t[1:] == t[:-1])
    starts = list(np.flatnonzero(cut)) + [n]
    out = []
    for a, b in zip(starts[:-1], starts[1:]):
        idx = list(range(a, b))
        if a > 0 and event[a - 1] and t[a] != t[a - 1] and seg[a] == seg[a - 1]:
            idx.insert(0, a - 1)
        d_of = list(idx)
        if event[idx[-1]] and len(idx) > 1:  # the event's state is the next piece's
            d_of[-1] = idx[-2]
        out.append((np.array(idx), np.array(d_of)))
    return out


def _acceleration(flight, i: int, d_of: int) -> np.ndarray:
    """d V/dt at record i from its stage's right-hand side, with record d_of's discrete state."""
    t, y, p, _, dyn = flight._point(i)
    d = np.ascontiguousarray(flight.d[d_of, :dyn.n_d])
    f = np.empty(NY)
    mod = dyn.module
    mod.compiled("rhs")(t, np.ascontiguousarray(y[:NY]), p, d, 0, f, np.zeros(mod.WORK))
    return f[IV:IV + 3].copy()


def states(flight, times, points: int = 2, exclude=None) -> np.ndarray:
    """(len(times), 6) positions (m) and velocities (m/s) at ``times`` (s), NaN outside
    the flight; ``points`` back values (2 to 10) per interpolation. ``exclude`` (a boolean
    mask over the records) leaves records out of the nodes (e.g. the print records, to
    check the interpolation against them)."""
    if not 2 <= points <= 10:
        raise ValueError(f"points: expected 2 to 10 back values (INTER holds 10), got {points}")
    t_all = np.asarray(flight.t, dtype=float)
    keep = np.ones(len(t_all), dtype=bool) if exclude is None else ~np.asarray(exclude, dtype=bool)
    ts = np.atleast_1d(np.asarray(times, dtype=float))
    out = np.full((ts.size, 6), np.nan)
    done = np.zeros(ts.size, dtype=bool)
    for idx, d_of in pieces(flight):
        sel_keep = keep[idx]
        idx, d_of = idx[sel_keep], d_of[sel_keep]
        if len(idx) < 2:
            continue
        tk = t_all[idx]
        inside = np.flatnonzero((ts >= tk[0]) & (ts <= tk[-1]) & ~done)
        if not inside.size:
            continue
        acc = np.array([_acceleration(flight, int(i), int(j)) for i, j in zip(idx, d_of)])
        r = flight.y[idx, IR:IR + 3]
        v = flight.y[idx, IV:IV + 3]
        m = min(points, len(idx))
        for q in inside:
            end = min(max(int(np.searchsorted(tk, ts[q], side="left")), 1), len(idx) - 1)  # the step's end
            # the step's two ends and the neighbours on either side, as centred as the piece allows
            first = min(max(end - 1 - (m - 2) // 2, 0), len(idx) - m)
            w = slice(first, first + m)
            H.position_velocity(ts[q], tk[w].copy(), np.ascontiguousarray(r[w]), np.ascontiguousarray(v[w]),
                                np.ascontiguousarray(acc[w]), out[q])
            done[q] = True
    return out if np.ndim(times) else out[0]
