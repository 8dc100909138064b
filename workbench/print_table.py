"""MAESTRO's printed trajectory tables (OUT1 and OUTPUT, CR-132910 l. 6490-6524; output
frames KOUTPT, l. 1011, 6468-6474): the state at print times in a chosen frame.

Print times (OUT1's print table TOUT/DTOUT, inputs 450-469): from the flight's start, a
print every DTOUT(i) while the time is below TOUT(i) (the last interval runs to the end);
the start and the end are printed too. ``interval`` alone is the one-row table, a print
every N seconds. The states at the print times are the Hermite interpolation on the
records (:mod:`workbench.interpolation`, MAESTRO's INTERP: OUT1 interpolates the print
times inside the last step), exact at a record.

Frames: the flight's states are in the integration frame (the case ephemeris's: icrf or
the ecliptic of J2000; icrf without one) about the flight's central body; a row is turned
to the output frame by ``M(t) = O(t) E``, E the fixed rotation to EME1950 and O(t) that of
:func:`workbench.frames.output_matrix` at the row's date. The velocity is the time
derivative of the printed position, ``M v + (dM/dt) r`` (dM/dt by a fourth-order central
difference, steps of 100 s), i.e. relative to the output frame: in a body-fixed frame the velocity
relative to the rotating body, in the lunar true equator the node's 18.6-year motion
(0.02 m/s at 2000 km) included.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from . import epochs, frames
from .interpolation import states as hermite_states

# s, the fourth-order central difference of the frame rotation: truncation omega^5 h^4 / 30
# below 1e-14 rad/s for the Earth's spin; long enough that the 1e-10 rad steps of the lunar
# body frame's angles (a sawtooth of about 7.5 s in workbench.frames.moon_fixed) stay below
# 2e-12 rad/s
DERIVATIVE_STEP = 100.0


def print_times(t0: float, t1: float, table: Sequence[tuple[float, float]]) -> np.ndarray:
    """The print times from t0 to t1 (s from the flight's start): t0, then TDUM = TOUTL +
    DTOUT(i) (OUT1 eq. (1)) with i the first row whose TOUT exceeds the last print TOUTL,
    and t1. Each time is t0 plus a sum of whole intervals, so a one-row table gives exactly
    t0 + k DT."""
    out = [t0]
    last, base, count = t0, t0, 0
    row = 0
    while True:
        while row < len(table) - 1 and last >= table[row][1]:
            row += 1
            base, count = last, 0
        count += 1
        t = base + count * table[row][0]  # no accumulated rounding over a long table
        if t >= t1 * (1.0 - 1e-15) - 1e-9:
            break
        out.append(t)
        last = t
    if t1 > out[-1]:
        out.append(t1)
    return np.array(out)


def integration_frame(case) -> str:
    """The frame of the case's states: its ephemeris's (icrf without one)."""
    eph = case.ephemeris
    frame = (eph.options.get("frame") if eph is not None else None) or "icrf"
    if eph is not None and "frame" not in eph.options:
        from .registry import default_registry

        frame = next((o.default for o in default_registry().get("ephemerides", eph.name).options
                      if o.name == "frame"), "icrf")
    return frame


def rows(flight, times, frame: str, integration: str = "icrf", points: int = 3) -> tuple[np.ndarray, list[str]]:
    """(n, 6) states at ``times`` (s from the flight's start) in ``frame`` (m, m/s) about the
    flight's centre at each time, and the centres."""
    if frame not in frames.OUTPUT_FRAMES:
        raise ValueError(f"frame: expected one of {', '.join(frames.OUTPUT_FRAMES)}, got {frame!r}")
    E = frames.integration_to_eme1950(integration)
    ts = np.asarray(times, dtype=float)
    s = hermite_states(flight, ts, points)
    epoch = flight.epoch
    if epoch is None and frame not in ("icrf", "j2000", "eme1950"):
        raise ValueError(f"frame: {frame} needs a date: the case has no epoch")
    t_rec = np.asarray(flight.t)
    centers = []
    out = np.empty_like(s)
    for i, t in enumerate(ts):
        k = min(int(np.searchsorted(t_rec, t, side="right")) - 1, len(t_rec) - 1)
        center = flight.center_at(max(k, 0)) or "earth"
        centers.append(center)

        def M(tt):
            mjd = frames.mjd_from_tdb_seconds((epoch or 0.0) + tt)
            return frames.output_matrix(frame, mjd, center) @ E

        m0 = M(t)
        h = DERIVATIVE_STEP
        dm = (M(t - 2 * h) - 8.0 * M(t - h) + 8.0 * M(t + h) - M(t + 2 * h)) / (12.0 * h)
        out[i, :3] = m0 @ s[i, :3]
        out[i, 3:] = m0 @ s[i, 3:] + dm @ s[i, :3]
    return out, centers


def text(flight, times, frame: str, integration: str = "icrf", points: int = 3, title: str = "") -> str:
    """The printed table: a header (case, frame, centre, epoch) and one line per print time:
    t (s), the TDB date, the centre, x y z (km), vx vy vz (km/s), r (km), v (km/s)."""
    states, centers = rows(flight, times, frame, integration, points)
    epoch = flight.epoch
    lines = [f"# {title}" if title else "# trajectory table",
             f"# frame: {frame} (states from the integration frame {integration}), Hermite interpolation on "
             f"{points} records",
             f"# epoch: {epochs.iso(epoch) if epoch is not None else 'none (times from the start)'}",
             f"# {'t_s':>14} {'date_tdb':>23} {'center':>8} {'x_km':>16} {'y_km':>16} {'z_km':>16} "
             f"{'vx_km_s':>13} {'vy_km_s':>13} {'vz_km_s':>13} {'r_km':>16} {'v_km_s':>13}"]
    for t, c, y in zip(np.asarray(times, dtype=float), centers, states):
        date = epochs.iso(epoch + t)[:-4] if epoch is not None else "-"  # the scale is in the header
        r, v = np.linalg.norm(y[:3]), np.linalg.norm(y[3:])
        lines.append(f"  {t:14.3f} {date:>23} {c:>8} " + " ".join(f"{x / 1e3:16.6f}" for x in y[:3]) + " "
                     + " ".join(f"{x / 1e3:13.9f}" for x in y[3:]) + f" {r / 1e3:16.6f} {v / 1e3:13.9f}")
    return "\n".join(lines) + "\n"
