"""``maestro-sun-moon``: MAESTRO's analytic Sun and Moon (PLANET, SOL, LUNA; NASA
CR-132910 l. 6526-6562, 7816-7869, 4188-4318), evaluated in compiled code
(:mod:`workbench.kernels.sun_moon`).

The Sun is SOL's mean-element ellipse; the Moon is, by ``moon``: ``mean`` (JMN = 1, LUNA's
mean elements), ``perturbed`` (JMN = 2, the mean elements with the solar perturbations of
eqs. (6)-(8)) or ``osculating`` (JMN = 4, a conic through the Moon's osculating elements at
``osculating_epoch``; MAESTRO reads them from its input XMOON/DXMOON, here they are taken
from the ``jpl-de`` Moon at that epoch). The data are geocentric; the other centres come
from the same relative states every ephemeris gives (the n-body force's central body, the
origin shifts of the engine), so a selenocentric or heliocentric flight needs no more.
Planets are not in it, as in MAESTRO (they came from the JPL tape, JMN = 3 or 5: the
``jpl-de`` plugin).

Accuracy against DE421 (measured in tests/kernels/test_sun_moon.py, 1960-2040, geocentric
directions): the Sun within 0.0092 deg; the mean Moon within 2.37 deg (rms 1.03: evection,
variation and the annual equation left out), the perturbed Moon within 0.33 deg (rms
0.089); the osculating Moon drifts from the DE Moon by 0.0073 deg in a day, 0.81 in a week.
LUNA's printed rates (``rates: printed``) put the Moon 31.7 deg off by 2040.
"""

from __future__ import annotations

import numpy as np

from workbench.ephemerides import Ephemeris, EphemerisError
from workbench.kernels import ephemeris as K
from workbench.kernels import sun_moon as SM
from workbench.options import Option

MOON_MODELS = {"mean": SM.MOON_MEAN, "perturbed": SM.MOON_PERTURBED, "osculating": SM.MOON_OSCULATING}
#: GM of the Earth + Moon for the osculating conic, m^3/s^2 (DE421: 398600.436 + 4902.800 km^3/s^2)
MU_EARTH_MOON = (398600.436233 + 4902.800076) * 1e9


class MaestroSunMoon(Ephemeris):
    """MAESTRO's analytic Sun and Moon about the Earth (JMN = 1, 2, 4)."""

    description = ("MAESTRO's analytic Sun and Moon (SOL, LUNA): mean, perturbed or osculating Moon; "
                   "Sun, Earth and Moon only")
    options = (Option("moon", str, "perturbed", choices=tuple(MOON_MODELS),
                      description="the Moon: mean (JMN 1), perturbed (JMN 2: evection, variation, annual terms) or "
                      "osculating (JMN 4: a conic through the DE Moon at osculating_epoch)"),
               Option("rates", str, "corrected", choices=("corrected", "printed"),
                      description="LUNA's element rates: corrected (the Supplement's) or as printed (l. 4232, 4270)"),
               Option("osculating_epoch", str, "1965-01-01T12:00:00",
                      description="epoch of the osculating Moon (ISO date, TDB)"),
               Option("frame", str, "icrf", choices=("icrf", "ecliptic", "of-date"),
                      description="frame of the states: icrf, ecliptic (of J2000) or of-date"))
    bodies = ("earth", "sun", "moon")
    model = K.MODEL_SUN_MOON
    native = K.FRAME_ECLIPTIC

    def __init__(self, moon: str = "perturbed", rates: str = "corrected",
                 osculating_epoch: str = "1965-01-01T12:00:00", frame: str = "icrf"):
        super().__init__(frame)
        if moon not in MOON_MODELS:
            raise EphemerisError(f"maestro-sun-moon: moon: unknown {moon!r} (valid: {', '.join(MOON_MODELS)})")
        if rates not in ("corrected", "printed"):
            raise EphemerisError(f"maestro-sun-moon: rates: unknown {rates!r} (valid: corrected, printed)")
        self.moon, self.printed = moon, rates == "printed"
        self.osculating_epoch = osculating_epoch

    def osculating_elements(self) -> np.ndarray:
        """[mu, a, e, i, Omega, omega, M0, t0] of the DE421 Moon about the Earth at
        ``osculating_epoch``, J2000 ecliptic (m, rad, s TDB past J2000)."""
        from workbench import epochs
        from workbench.astro import elements

        from .jpl import JplDE

        try:
            t0 = epochs.parse(self.osculating_epoch)
        except ValueError as exc:
            raise EphemerisError(f"maestro-sun-moon: osculating_epoch: {exc}") from None
        s = JplDE(frame="ecliptic").state("moon", "earth", t0)
        el = elements(MU_EARTH_MOON, s[:3], s[3:])
        return np.array([MU_EARTH_MOON, el.a, el.e, el.inc, el.raan, el.argp, el.mean_anomaly, t0])

    def body_data(self, body, t_start, t_end):
        printed = 1.0 if self.printed else 0.0
        if body == "earth":
            return np.array([0.0, printed])
        if body == "sun":
            return np.array([float(SM.SUN), printed])
        kind = MOON_MODELS[self.moon]
        if kind == SM.MOON_OSCULATING:
            return np.concatenate([[float(kind), printed], self.osculating_elements()])
        return np.array([float(kind), printed])
