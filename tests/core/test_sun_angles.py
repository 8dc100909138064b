"""workbench.sun_angles: SUNMIN (CR-132910 l. 8006-8047) against brute force, the least angle
over 200 001 points of the slerp from X to Y (an independent sampling of the arc), on random
triples; and the angle function against arccos where that is well conditioned."""

import math

import numpy as np

from workbench.sun_angles import angle, sun_min


def _brute(x, y, z, n=200_001):
    x, y = x / np.linalg.norm(x), y / np.linalg.norm(y)
    om = math.acos(np.clip(x @ y, -1.0, 1.0))
    s = np.linspace(0.0, 1.0, n)[:, None]
    arc = (np.sin((1 - s) * om) * x + np.sin(s * om) * y) / math.sin(om)
    zc = z / np.linalg.norm(z)
    return float(np.min(np.arccos(np.clip(arc @ zc, -1.0, 1.0))))


def test_sun_min_equals_the_least_angle_along_the_arc():
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(40):
        x, y, z = rng.normal(size=(3, 3)) * rng.uniform(0.5, 3.0, size=(3, 1))
        worst = max(worst, abs(sun_min(x, y, z) - _brute(x, y, z)))
    assert worst < 1e-6  # rad: the sampling's step is 1.6e-5 rad at most, its error quadratic (measured 1e-10)


def test_the_cases_of_sun_min():
    x, y = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    assert abs(sun_min(x, y, [1.0, 1.0, 1.0]) - math.asin(1 / math.sqrt(3))) < 1e-15  # above the arc
    assert abs(sun_min(x, y, [-1.0, 0.0, 0.0]) - math.pi / 2) < 1e-15  # beyond X: the angle to Y
    assert sun_min(x, x, [0.0, 0.0, 1.0]) == angle(x, [0.0, 0.0, 1.0])  # no turn


def test_angle():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a, b = rng.normal(size=(2, 3))
        ref = math.acos(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
        assert abs(angle(a, b) - ref) < 1e-12
    assert angle([1.0, 0, 0], [1.0, 1e-9, 0]) == math.atan2(1e-9, 1.0)
