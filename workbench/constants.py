"""Physical constants: NBODY's Table I (TN D-7543, l. 3132-3157) and derived values.

The gravitational parameter of the Sun is Table I's 2.959122083e-4 AU^3/day^2 in SI;
the body masses are Table I's reciprocal masses (Sun = 1). Standard gravity g is the
9.80665 m/s^2 that every printed check of the manual reproduces (inventory sec. 5).
"""

AU = 1.495978730e11  # m
GM_SUN_AU_DAY = 2.959122083e-4  # AU^3/day^2
MU_SUN = GM_SUN_AU_DAY * AU**3 / 86400.0**2  # 1.3271244617e20 m^3/s^2
G0 = 9.80665  # m/s^2
EARTH_ROTATION = 7.29211515e-5  # rad/s
EARTH_RADIUS = 6378160.0  # m, equatorial a_e
J2, J3, J4 = 1082.7e-6, -2.56e-6, -1.58e-6

# name: (reciprocal mass, Sun = 1; sphere-of-influence radius, m; mean radius, m)
# Radii are not in Table I; they serve only the altitude output.
BODIES = {
    "sun": (1.0, 1.0e20, 6.957e8),
    "mercury": (5983000.0, 1.0e8, 2.4397e6),
    "venus": (408522.0, 6.14e8, 6.0518e6),
    "earth-moon": (328900.1, 9.25e8, EARTH_RADIUS),
    "mars": (3098700.0, 5.78e8, 3.3962e6),
    "jupiter": (1047.3908, 4.81e10, 7.1492e7),
    "saturn": (3499.2, 5.46e10, 6.0268e7),
    "uranus": (22930.0, 5.17e10, 2.5559e7),
    "neptune": (19260.0, 8.61e10, 2.4764e7),
    "pluto": (1812000.0, 3.81e10, 1.1883e6),
    "earth": (332945.6, 9.25e8, EARTH_RADIUS),
    "moon": (332945.6 * 81.3010, 1.60e8, 1.7374e6),  # Table I gives the Earth/Moon mass ratio 81.3010
}


def mu_of(body: str) -> float:
    """Gravitational parameter of a Table I body, m^3/s^2."""
    return MU_SUN / BODIES[body][0]
