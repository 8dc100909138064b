"""The Butcher tableaus of the compiled integrators (workbench/kernels/tableaus.py).

Order conditions from rooted trees (Hairer, Norsett, Wanner, *Solving Ordinary
Differential Equations I*, 2nd ed., sec. II.2, Theorem 2.13): a method has order p when
b . Phi(t) = 1 / gamma(t) for every rooted tree t of at most p vertices (200 trees to
order 8), Phi(t)_i = prod over the root's subtrees u of (A Phi(u))_i. Then the observed
convergence on a circular Kepler orbit (one period, fixed steps of 1/8 to 1/64 of it): the
fitted slope of log error against log steps is about 8 (the errors run from 1e-5 to 1e-13;
eccentric orbits at such coarse steps are not yet in the asymptotic range).
"""

from functools import lru_cache
from itertools import combinations_with_replacement

import numpy as np
import pytest

from workbench.kernels import tableaus as T


@lru_cache(maxsize=None)
def trees(n: int) -> tuple:
    """All rooted trees of n vertices, each a sorted tuple of its root's subtrees."""
    if n == 1:
        return ((),)
    out = set()
    for parts in _partitions(n - 1):
        for choice in _choose(parts):
            out.add(tuple(sorted(choice)))
    return tuple(sorted(out))


@lru_cache(maxsize=None)
def _partitions(n: int, largest: int | None = None) -> tuple:
    """Partitions of n into non-increasing parts (the sizes of the root's subtrees)."""
    largest = n if largest is None else largest
    if n == 0:
        return ((),)
    return tuple((k,) + rest for k in range(min(n, largest), 0, -1) for rest in _partitions(n - k, k))


def _choose(parts):
    """Every multiset of subtrees with the given sizes."""
    if not parts:
        yield ()
        return
    k = parts[0]
    count = sum(1 for q in parts if q == k)
    for group in combinations_with_replacement(trees(k), count):
        for rest in _choose(parts[count:]):
            yield group + rest


def order(t) -> int:
    return 1 + sum(order(u) for u in t)


def gamma(t) -> int:
    g = order(t)
    for u in t:
        g *= gamma(u)
    return g


def phi(t, A):
    out = np.ones(A.shape[0])
    for u in t:
        out = out * (A @ phi(u, A))
    return out


def worst_defect(A, b, p: int) -> float:
    """The largest |b . Phi(t) - 1/gamma(t)| over the trees of at most p vertices."""
    return max(abs(b @ phi(t, A) - 1.0 / gamma(t)) for n in range(1, p + 1) for t in trees(n))


def _with_new_point(A, b):
    """The tableau extended by the stage f(t + h, y_new) that DOP853's error weights use."""
    s = A.shape[0]
    Ax = np.zeros((s + 1, s + 1))
    Ax[:s, :s] = A
    Ax[s, :s] = b
    return Ax


def test_there_are_200_trees_to_order_8():
    # the number of rooted trees (OEIS A000081: 1, 1, 2, 4, 9, 20, 48, 115)
    assert [len(trees(n)) for n in range(1, 9)] == [1, 1, 2, 4, 9, 20, 48, 115]


@pytest.mark.parametrize("A, c", [(T.DOP853_A, T.DOP853_C), (T.RK87_A, T.RK87_C)], ids=["dop853", "rk87"])
def test_nodes_are_the_row_sums(A, c):
    assert np.abs(A.sum(axis=1) - c[:A.shape[0]]).max() < 1e-14


@pytest.mark.parametrize("A, b", [(T.DOP853_A, T.DOP853_B), (T.RK87_A, T.RK87_B)], ids=["dop853", "rk87"])
def test_propagating_weights_have_order_8(A, b):
    # the coefficients are printed to 16 digits: conditions hold to a few units of 1e-15
    assert worst_defect(A, b, 8) < 1e-13
    # and not order 9 (a method of order 8 exactly; checks that the test can fail)
    assert worst_defect(A, b, 9) > 1e-6


def test_rk87_embedded_weights_have_order_7():
    assert worst_defect(T.RK87_A, T.RK87_BHAT, 7) < 1e-13
    assert worst_defect(T.RK87_A, T.RK87_BHAT, 8) > 1e-6


@pytest.mark.parametrize("E, p", [(T.DOP853_E5, 5), (T.DOP853_E3, 3)], ids=["e5", "e3"])
def test_dop853_error_estimators(E, p):
    """b - E is the weight vector of DOP853's embedded solution of order p (over the 12
    stages and f(t + h, y_new))."""
    Ax = _with_new_point(T.DOP853_A, T.DOP853_B)
    bx = np.append(T.DOP853_B, 0.0)
    assert worst_defect(Ax, bx - E, p) < 1e-13


def _kepler_error(A, b, steps: int) -> float:
    """Position error (in units of the radius) after one period of a circular orbit,
    mu = r = 1, integrated with fixed steps."""
    y0 = np.array([1.0, 0.0, 0.0, 1.0])

    def f(y):
        r3 = (y[0] ** 2 + y[1] ** 2) ** 1.5
        return np.array([y[2], y[3], -y[0] / r3, -y[1] / r3])

    h = 2 * np.pi / steps
    s = len(b)
    y = y0.copy()
    for _ in range(steps):
        K = np.zeros((s, 4))
        for i in range(s):
            K[i] = f(y + h * (A[i, :i] @ K[:i]))
        y = y + h * (b @ K)
    return float(np.hypot(y[0] - y0[0], y[1] - y0[1]))


@pytest.mark.parametrize("A, b", [(T.DOP853_A, T.DOP853_B), (T.RK87_A, T.RK87_B)], ids=["dop853", "rk87"])
def test_observed_order_on_a_kepler_orbit(A, b):
    steps = np.array([8, 16, 32, 64])
    errors = np.array([_kepler_error(A, b, n) for n in steps])
    slope = -np.polyfit(np.log2(steps), np.log2(errors), 1)[0]
    # measured: 7.95 (DOP853), 8.84 (RK8(7)13M, whose leading error term is small)
    assert 7.5 < slope < 9.5, (errors, slope)
