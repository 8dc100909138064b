"""``nbody-table1``: NBODY's analytic ephemeris, time-dependent mean orbital elements of
the planets in the mean ecliptic and equinox of date (TN D-7543 l. 160-185: "elliptic
orbits ... computed as a function of the departure Julian date in accordance with ...
reference 8"), with Table I's masses and sphere-of-influence radii (l. 3132-3157).

The report does not print the element polynomials of its ref. 8 (JPL TR 32-1306). These
are the modern equivalents of the same kind: the mean elements referred to the mean
equinox and ecliptic of date of J. Meeus, *Astronomical Algorithms* (2nd ed., 1998),
Table 31.A (from the VSOP87 theory of Bretagnon and Francou), cubic in T, the Julian
centuries of TDB from J2000: mean longitude L, semimajor axis a (AU), eccentricity e,
inclination i, longitude of the node Omega and longitude of the perihelion varpi (deg).
Pluto, which Table 31.A lacks, takes E. M. Standish's Keplerian elements for 1800-2050
(JPL SSD, "Keplerian Elements for Approximate Positions of the Major Planets", Table 1,
J2000 ecliptic) with the general precession in longitude, 1.396971 deg per century, added
to L, varpi and Omega to refer them to the equinox of date (the 47 arcsec per century
motion of the ecliptic is left out: at most 1e-4 rad over 2050-1950). The Earth and the
Earth-Moon barycentre share Table 31.A's Earth (NBODY's bodies 4 and 11); the Sun is the
origin. The accuracy against DE421 from 1950 to 2050 is measured in
tests/kernels/test_ephemerides.py.
"""

from __future__ import annotations

import numpy as np

from workbench.constants import MU_SUN
from workbench.ephemerides import Ephemeris
from workbench.kernels import ephemeris as K
from workbench.options import Option

_P = 1.396971  # general precession in longitude, deg per Julian century (5029.0966")

# name: (L, a, e, i, Omega, varpi), each (c0, c1, c2, c3) in T (Meeus Table 31.A)
ELEMENTS = {
    "mercury": ((252.250906, 149474.0722491, 0.00030350, 0.000000018), (0.387098310, 0.0, 0.0, 0.0),
                (0.20563175, 0.000020407, -0.0000000283, -0.00000000018),
                (7.004986, 0.0018215, -0.00001810, 0.000000056),
                (48.330893, 1.1861883, 0.00017542, 0.000000215),
                (77.456119, 1.5564776, 0.00029544, 0.000000009)),
    "venus": ((181.979801, 58519.2130302, 0.00031014, 0.000000015), (0.723329820, 0.0, 0.0, 0.0),
              (0.00677192, -0.000047765, 0.0000000981, 0.00000000046),
              (3.394662, 0.0010037, -0.00000088, -0.000000007),
              (76.679920, 0.9011206, 0.00040618, -0.000000093),
              (131.563703, 1.4022288, -0.00107618, -0.000005678)),
    "earth": ((100.466457, 36000.7698278, 0.00030322, 0.000000020), (1.000001018, 0.0, 0.0, 0.0),
              (0.01670863, -0.000042037, -0.0000001267, 0.00000000014), (0.0, 0.0, 0.0, 0.0),
              (0.0, 0.0, 0.0, 0.0), (102.937348, 1.7195366, 0.00045688, -0.000000018)),
    "mars": ((355.433000, 19141.6964471, 0.00031052, 0.000000016), (1.523679342, 0.0, 0.0, 0.0),
             (0.09340065, 0.000090484, -0.0000000806, -0.00000000025),
             (1.849726, -0.0006011, 0.00001276, -0.000000007),
             (49.558093, 0.7720959, 0.00001557, 0.000002267),
             (336.060234, 1.8410449, 0.00013477, 0.000000536)),
    "jupiter": ((34.351519, 3036.3027748, 0.00022330, 0.000000037), (5.202603209, 0.0000001913, 0.0, 0.0),
                (0.04849793, 0.000163225, -0.0000004714, -0.00000000201),
                (1.303267, -0.0054965, 0.00000466, -0.000000002),
                (100.464407, 1.0209774, 0.00040315, 0.000000404),
                (14.331207, 1.6126352, 0.00103042, -0.000004464)),
    "saturn": ((50.077444, 1223.5110686, 0.00051908, -0.000000030), (9.554909192, -0.0000021390, 0.000000004, 0.0),
               (0.05554814, -0.000346641, -0.0000006436, 0.00000000340),
               (2.488879, -0.0037362, -0.00001519, 0.000000087),
               (113.665503, 0.8770880, -0.00012176, -0.000002249),
               (93.057237, 1.9637613, 0.00083753, 0.000004928)),
    "uranus": ((314.055005, 429.8640561, 0.00030390, 0.000000026), (19.218446062, -0.0000000372, 0.00000000098, 0.0),
               (0.04638122, -0.000027293, 0.0000000789, 0.00000000024),
               (0.773197, 0.0007744, 0.00003749, -0.000000092),
               (74.005957, 0.5211278, 0.00133947, 0.000018484),
               (173.005291, 1.4863790, 0.00021406, 0.000000434)),
    "neptune": ((304.348665, 219.8833092, 0.00030882, 0.000000018), (30.110386869, -0.0000001663, 0.00000000069, 0.0),
                (0.00945575, 0.000006033, 0.0, -0.00000000005),
                (1.769953, -0.0093082, -0.00000708, 0.000000027),
                (131.784057, 1.1022039, 0.00025952, -0.000000637),
                (48.120276, 1.4262957, 0.00038434, 0.000000020)),
    "pluto": ((238.92903833, 145.20780515 + _P, 0.0, 0.0), (39.48211675, -0.00031596, 0.0, 0.0),
              (0.24882730, 0.00005170, 0.0, 0.0), (17.14001206, 0.00004818, 0.0, 0.0),
              (110.30393684, -0.01183482 + _P, 0.0, 0.0), (224.06891629, -0.04062942 + _P, 0.0, 0.0)),
}
ELEMENTS["earth-moon"] = ELEMENTS["earth"]


class NbodyTable1(Ephemeris):
    """NBODY's analytic ephemeris: mean elements of date (Meeus Table 31.A), Table I masses."""

    description = ("NBODY's analytic ephemeris: mean orbital elements of date (ref. 8; Meeus Table 31.A), "
                   "mean ecliptic and equinox of date")
    options = (Option("frame", str, "of-date", choices=("of-date", "ecliptic", "icrf"),
                      description="frame of the states: of-date (NBODY's mean ecliptic and equinox of date), "
                      "ecliptic (of J2000) or icrf"),)
    bodies = ("sun",) + tuple(ELEMENTS)
    model = K.MODEL_ELEMENTS
    native = K.FRAME_OF_DATE

    def __init__(self, frame: str = "of-date"):
        super().__init__(frame)

    def body_data(self, body, t_start, t_end):
        if body == "sun":
            return np.zeros(K.ELEMENT_WORDS)
        rows = ELEMENTS[body]
        return np.array([c for row in rows for c in row] + [MU_SUN])
