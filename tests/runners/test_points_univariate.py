"""The pieces level 2 and the sweeps share: the extrapolation of X (l. 1196, 1204-1208)
and the univariate search cycle (l. 880-884, 1143)."""

from types import SimpleNamespace

import numpy as np
import pytest

from workbench.runners.points import extrapolate
from workbench.runners.univariate import univariate_cycle


def test_extrapolation_orders():
    xs = [np.array([1.0, -2.0]), np.array([3.0, 0.0])]
    # one solution: that solution (the second point of a manual sweep, l. 1194)
    assert extrapolate([0.0], xs[:1], 5.0)[0] == pytest.approx(xs[0])
    # two: linear (l. 1196); the error order p = 2 drives the step control
    est, p = extrapolate([0.0, 1.0], xs, 2.5)
    assert est == pytest.approx([6.0, 3.0]) and p == 2
    # MORDER = 2 over MAXPTS = 3 points: exact for a parabola
    ts = [0.0, 1.0, 2.0, 3.0]
    par = [np.array([t * t - t]) for t in ts]
    est, p = extrapolate(ts, par, 4.5, order=2, points=3)
    assert est == pytest.approx([4.5 * 4.5 - 4.5]) and p == 3
    # least squares when MAXPTS exceeds the order + 1: y = t -+ 0.1 at t = 0..3 fits
    # y = t - 0.06 + 0.04 t (slope 0.2 / 5, intercept -0.04 * 1.5), so y(4) = 4.1
    est, _ = extrapolate(ts, [np.array([t + (0.1 if k % 2 else -0.1)]) for k, t in enumerate(ts)], 4.0,
                         order=1, points=4)
    assert est == pytest.approx([4.1], abs=1e-12)


def test_univariate_cycle_minimizes_along_each_variable():
    target = np.array([3.0, -2.0])

    def trial(x, best):
        return SimpleNamespace(x=x, f=float(np.sum((x - target) ** 2)))

    best = trial(np.zeros(2), None)
    steps = np.array([0.1, 0.1])
    for _ in range(30):
        best, _ = univariate_cycle(trial, best, steps, lambda c, b: c.f < b.f)
    assert best.x == pytest.approx(target, abs=1e-3)


def test_univariate_cycle_doubles_from_the_distance_moved():
    # a trial that moves only half as far as asked (level 2's cut-back, l. 1153)
    asked = []

    def trial(x, best):
        asked.append(x[0])
        moved = best.x + 0.5 * (x - best.x)
        return SimpleNamespace(x=moved, f=-moved[0] if moved[0] < 10 else 1e9)

    start = SimpleNamespace(x=np.array([0.0]), f=0.0)
    univariate_cycle(trial, start, np.array([1.0]), lambda c, b: c.f < b.f)
    # asked 1 (moved 0.5), then 0.5 + 2 * 0.5 = 1.5 (moved 1.0), then 1.0 + 2 * 0.5 = 2.0 ...
    assert asked[:3] == pytest.approx([1.0, 1.5, 2.0])
