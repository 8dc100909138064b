"""``jpl-de``: a JPL Development Ephemeris read through jplephem's SPK reader, evaluated in
compiled code from its Chebyshev segments.

The kernel is any ``.bsp`` file given by path, by default the DE421 that the
``skyfield-data`` package ships (1899-07-29 to 2053-10-09; Folkner et al., IPN Progress
Report 42-178, 2009). For each body the segments from the solar-system barycentre to it
are chained (Earth = SSB -> Earth-Moon barycentre -> Earth); for a flight only the records
of its time window are packed (kilometres turned into metres), so a year of Jupiter is a
few hundred floats. States are in the ICRF (the kernel's frame) or, rotated about x by the
obliquity of J2000 (84381.448 arcsec), in the ecliptic of J2000.
"""

from __future__ import annotations

import atexit
import math
from functools import lru_cache
from pathlib import Path

import numpy as np

from workbench.ephemerides import Ephemeris, EphemerisError
from workbench.kernels import ephemeris as K
from workbench.options import Option

# NAIF ids: the body itself where the kernel has it, else its system barycentre
NAIF = {"sun": (10,), "mercury": (199, 1), "venus": (299, 2), "earth-moon": (3,), "earth": (399,),
        "moon": (301,), "mars": (499, 4), "jupiter": (599, 5), "saturn": (699, 6), "uranus": (799, 7),
        "neptune": (899, 8), "pluto": (999, 9)}


def default_kernel() -> Path:
    """DE421 as the ``skyfield-data`` package installs it."""
    try:
        import skyfield_data
    except ImportError:  # pragma: no cover - a dependency of the workbench
        raise EphemerisError("jpl-de: the skyfield-data package (DE421) is not installed; give kernel: PATH.bsp")
    return Path(skyfield_data.__file__).parent / "data" / "de421.bsp"


@lru_cache(maxsize=8)
def _open(path: str):
    from jplephem.spk import SPK

    try:
        spk = SPK.open(path)
        atexit.register(spk.close)  # the kernel stays mapped for the process's flights
        return spk
    except FileNotFoundError:
        raise EphemerisError(f"jpl-de: no kernel file {path}") from None
    except (OSError, ValueError) as exc:
        raise EphemerisError(f"jpl-de: {path} is not a readable SPK kernel ({exc})") from None


class JplDE(Ephemeris):
    """A JPL DE kernel (DE421 from skyfield-data by default), Chebyshev segments in p."""

    description = "JPL DE ephemeris (.bsp via jplephem; DE421 of skyfield-data by default), ICRF or ecliptic J2000"
    options = (Option("kernel", str, "", description="path of a .bsp kernel (empty: DE421 of skyfield-data)"),
               Option("frame", str, "ecliptic", choices=("ecliptic", "icrf", "of-date"),
                      description="frame of the states: ecliptic (of J2000), icrf, or of-date"))
    bodies = tuple(NAIF)
    model = K.MODEL_CHEBYSHEV
    native = K.FRAME_ICRF

    def __init__(self, kernel: str = "", frame: str = "ecliptic"):
        super().__init__(frame)
        self.path = str(Path(kernel).expanduser()) if kernel else str(default_kernel())
        self._spk = None

    @property
    def spk(self):
        if self._spk is None:
            self._spk = _open(self.path)
        return self._spk

    def _segments(self):
        by_target: dict[int, list] = {}
        for s in self.spk.segments:
            if s.data_type != 2:
                continue
            by_target.setdefault(s.target, []).append(s)
        return by_target

    def chain(self, body: str, t_start: float, t_end: float) -> list:
        """The segments from the barycentre to ``body`` that cover [t_start, t_end]."""
        self.check_body(body)
        by_target = self._segments()
        target = next((n for n in NAIF[body] if n in by_target), None)
        if target is None:
            raise EphemerisError(f"jpl-de: {Path(self.path).name} has no segment for {body}")
        out = []
        while target != 0:
            seg = next((s for s in by_target.get(target, ()) if s.start_second <= t_start and t_end <= s.end_second),
                       None)
            if seg is None:
                spans = [(s.start_jd, s.end_jd) for s in by_target.get(target, ())]
                raise EphemerisError(f"jpl-de: {Path(self.path).name} does not cover {body} over the flight "
                                     f"(JD {2451545.0 + t_start / 86400.0:.1f} to {2451545.0 + t_end / 86400.0:.1f}; "
                                     f"the kernel spans JD {spans})")
            out.append(seg)
            target = seg.center
        return out

    def body_data(self, body, t_start, t_end):
        words = [0.0]
        for seg in self.chain(body, t_start, t_end):
            init, intlen, coef = seg.load_array()  # JD and days (TDB); coef (3, n_records, n_coefficients), km
            init, intlen = (init - 2451545.0) * 86400.0, intlen * 86400.0
            # one record of margin each side: a time a rounding error before a record's start
            # (an epoch converted from a calendar date) must not fall outside the packed window
            first = max(0, int(math.floor((t_start - init) / intlen)) - 1)
            last = min(coef.shape[1] - 1, int(math.floor((t_end - init) / intlen)) + 1)
            block = np.ascontiguousarray(coef[:, first:last + 1, :].transpose(1, 0, 2)) * 1000.0
            words += [1.0, init + first * intlen, intlen, float(last - first + 1), float(coef.shape[2])]
            words += block.ravel().tolist()
            words[0] += 1.0
        return np.array(words)
