"""CCSDS Orbit Ephemeris Message (OEM, CCSDS 502.0-B-2/-3, KVN form) of any trajectory.

:func:`write` takes a flown :class:`workbench.engine.flight.Flight` (or plain arrays) and
writes one OEM segment per central body: a sphere-of-influence origin shift starts a new
segment with its own ``CENTER_NAME``, as the standard asks for a change of centre. Times
are TDB calendar dates (``TIME_SYSTEM = TDB``) of epoch + t; states in km and km/s, as the
standard's KVN data lines require; records at the same time (an event recorded twice) keep
the last. :func:`read` parses the data back (for checks and for scripts).
"""

from __future__ import annotations

import datetime as _dt
import io
from pathlib import Path
from typing import Sequence

import numpy as np

from . import epochs

FRAMES = {"icrf": "ICRF", "ecliptic": "ECLIPJ2000", "eme1950": "EME1950", "j2000": "EME2000"}


def _center_name(body: str) -> str:
    return {"earth-moon": "EARTH-MOON BARYCENTER"}.get(body, body.upper())


def _segments(t, y, centers):
    """(center, indices) runs of equal centre, times strictly increasing within each."""
    out = []
    start = 0
    for i in range(1, len(t) + 1):
        if i == len(t) or centers[i] != centers[start]:
            idx = [j for j in range(start, i)]
            keep = [j for k, j in enumerate(idx) if k == len(idx) - 1 or t[idx[k + 1]] > t[j]]
            out.append((centers[start], keep))
            start = i
    return out


def write(target, flight=None, *, times: Sequence[float] | None = None, states=None, epoch: float | None = None,
          center: str | None = None, frame: str = "icrf", object_name: str = "SPACECRAFT",
          object_id: str = "NONE", originator: str = "trajectory-workbench") -> str:
    """Write an OEM to ``target`` (a path or a text stream; None: return the text only).

    Either ``flight`` (its records, centres and epoch) or ``times`` (s after ``epoch``),
    ``states`` ((n, 6) m, m/s), ``epoch`` (TDB s past J2000) and ``center``. ``frame`` is
    the integration frame (icrf, ecliptic of J2000, eme1950, j2000) or any CCSDS name."""
    if flight is not None:
        t = np.asarray(flight.t, float)
        y = np.asarray(flight.y, float)[:, :6]
        ep = flight.epoch if flight.epoch is not None else 0.0
        cs = [flight.center_at(i) for i in range(len(t))]
    else:
        if times is None or states is None or center is None:
            raise ValueError("oem.write: give a flight, or times, states and center")
        t = np.asarray(times, float)
        y = np.asarray(states, float)
        if y.shape != (t.size, 6):
            raise ValueError(f"oem.write: states must be (n, 6) for n = {t.size} times, got {y.shape}")
        ep = 0.0 if epoch is None else float(epoch)
        cs = [center] * t.size
    if not np.all(np.isfinite(y)):
        raise ValueError("oem.write: the trajectory has non-finite states")
    ref = FRAMES.get(frame, frame)
    out = io.StringIO()
    created = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%S")
    out.write(f"CCSDS_OEM_VERS = 2.0\nCREATION_DATE = {created}\nORIGINATOR = {originator}\n")
    for body, idx in _segments(t, y, cs):
        first, last = idx[0], idx[-1]
        out.write("\nMETA_START\n")
        out.write(f"OBJECT_NAME = {object_name}\nOBJECT_ID = {object_id}\nCENTER_NAME = {_center_name(body)}\n")
        out.write(f"REF_FRAME = {ref}\nTIME_SYSTEM = TDB\n")
        out.write(f"START_TIME = {_date(ep + t[first])}\nSTOP_TIME = {_date(ep + t[last])}\n")
        out.write("META_STOP\n\n")
        for j in idx:
            s = y[j] / 1e3
            out.write(f"{_date(ep + t[j])} " + " ".join(f"{v: .16e}" for v in s) + "\n")
    text = out.getvalue()
    if target is None:
        return text
    if hasattr(target, "write"):
        target.write(text)
    else:
        Path(target).write_text(text)
    return text


def _date(tdb_s: float) -> str:
    return epochs.iso(tdb_s, "TDB", digits=6)[:-4]  # the TIME_SYSTEM line names the scale


def read(source) -> list[dict]:
    """The segments of an OEM: ``{"meta": {...}, "tdb": (n,) s past J2000, "states": (n, 6) m, m/s}``."""
    text = source.read() if hasattr(source, "read") else Path(source).read_text()
    segs, meta, rows, in_meta = [], None, [], False
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith("COMMENT"):
            continue
        if line == "META_START":
            if meta is not None:
                segs.append((meta, rows))
            meta, rows, in_meta = {}, [], True
        elif line == "META_STOP":
            in_meta = False
        elif in_meta:
            k, v = (x.strip() for x in line.split("=", 1))
            meta[k] = v
        elif meta is not None and "=" not in line:
            parts = line.split()
            rows.append((epochs.parse(parts[0], "TDB"), [float(x) * 1e3 for x in parts[1:7]]))
    if meta is not None:
        segs.append((meta, rows))
    return [{"meta": m, "tdb": np.array([r[0] for r in rs]), "states": np.array([r[1] for r in rs])}
            for m, rs in segs]
