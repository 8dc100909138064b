"""What ephemeris plugins share (plugin kind ``ephemerides``): body names, frames, and the
Python side's evaluation through the same compiled kernels the flights use.

An ephemeris plugin packs the data of a list of bodies over a time window into one block of
floats (:meth:`Ephemeris.block`, layout in :mod:`workbench.kernels.ephemeris`); the n-body
force puts it in the parameter vector, and the command line, departure states and arrival
targets evaluate it with :func:`workbench.kernels.ephemeris.states`. Times are TDB seconds
past J2000 (:mod:`workbench.epochs`), states SI.
"""

from __future__ import annotations

from typing import ClassVar, Sequence

import numpy as np

from .errors import WorkbenchError
from .kernels import ephemeris as K

FRAMES = {"icrf": K.FRAME_ICRF, "ecliptic": K.FRAME_ECLIPTIC, "of-date": K.FRAME_OF_DATE}
#: NBODY's body indexes (NUMBOD, l. 1272-1281) and the Moon
NBODY_INDEX = {"sun": 1, "mercury": 2, "venus": 3, "earth-moon": 4, "mars": 5, "jupiter": 6, "saturn": 7,
               "uranus": 8, "neptune": 9, "pluto": 10, "earth": 11, "moon": 12}  # Table I's 12th row


class EphemerisError(WorkbenchError):
    """A body, frame or time the ephemeris cannot give."""


class Ephemeris:
    """Base of ephemeris plugins: ``bodies`` they know, ``native`` frame, :meth:`data` per body.

    Subclasses implement ``model`` (a kernels.ephemeris MODEL_* code), ``native`` (FRAME_*)
    and :meth:`body_data` (the floats of one body over a window)."""

    description: ClassVar[str] = ""
    options: ClassVar[tuple] = ()
    bodies: ClassVar[tuple[str, ...]] = ()
    model: ClassVar[int] = 0
    native: ClassVar[int] = K.FRAME_ICRF

    def __init__(self, frame: str = "ecliptic", **options):
        if frame not in FRAMES:
            raise EphemerisError(f"unknown frame {frame!r} (valid: {', '.join(FRAMES)})")
        self.frame = frame

    def body_data(self, body: str, t_start: float, t_end: float) -> np.ndarray:
        raise NotImplementedError

    def check_body(self, body: str) -> None:
        if body not in self.bodies:
            raise EphemerisError(f"{type(self).__name__}: no ephemeris of {body!r} (bodies: {', '.join(self.bodies)})")

    def block(self, bodies: Sequence[str], t_start: float, t_end: float, frame: str | None = None) -> np.ndarray:
        """The packed ephemeris block of ``bodies`` (index k = position in the list) valid on
        [t_start, t_end] (TDB s past J2000), states given in ``frame`` (the plugin's own by
        default)."""
        frame = frame or self.frame
        if frame not in FRAMES:
            raise EphemerisError(f"unknown frame {frame!r} (valid: {', '.join(FRAMES)})")
        for b in bodies:
            self.check_body(b)
        head = [float(self.model), float(len(bodies)), float(FRAMES[frame]), float(self.native)]
        parts, offsets = [], []
        at = K.HEADER + len(bodies)
        for b in bodies:
            d = np.asarray(self.body_data(b, t_start, t_end), dtype=float)
            offsets.append(float(at))
            parts.append(d)
            at += d.size
        return np.concatenate([np.array(head + offsets)] + parts)

    def window_block(self, bodies: Sequence[str], inputs) -> np.ndarray:
        """The block of ``bodies`` for a flight: from two days before the epoch
        (``inputs['epoch']``) to 30 days past the end of the last stage, in whole days (so
        that the perturbed flights of a level-1 iteration share one packed block)."""
        t0 = float(inputs.get("epoch", 0.0))
        span = sum(v for k, v in inputs.items() if k.startswith("stage[") and k.endswith("].duration"))
        lo = np.floor(t0 / 86400.0 - 2.0) * 86400.0
        hi = np.ceil((t0 + span) / 86400.0 + 30.0) * 86400.0
        key = (tuple(bodies), lo, hi)
        cache = self.__dict__.setdefault("_blocks", {})
        if key not in cache:
            if len(cache) > 16:
                cache.clear()
            cache[key] = self.block(bodies, lo, hi)
        return cache[key]

    def state(self, body: str, center: str, t, frame: str | None = None) -> np.ndarray:
        """(6,) or (n, 6): position (m) and velocity (m/s) of ``body`` about ``center`` at TDB
        seconds past J2000 ``t`` (a number or an array)."""
        times = np.atleast_1d(np.asarray(t, dtype=float))
        names = [body] if center == body else [body, center]
        blk = self.block(names, float(times.min()), float(times.max()), frame)
        out = np.empty((times.size, 6))
        if center == body:
            out[:] = 0.0
        else:
            K.states(blk, 0, 0, 1, times, out)
        if not np.all(np.isfinite(out)):
            raise EphemerisError(f"{type(self).__name__}: no data for {body} about {center} at every time asked")
        return out[0] if np.ndim(t) == 0 else out
