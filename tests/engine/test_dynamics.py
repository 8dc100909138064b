"""The compiled state, adjoint and sensitivity equations against independent truth.

Truth here is the calculus itself: the adjoint equations (46) are -dH/d(state) of the
Hamiltonian H = Lambda_r.V + Lambda.g + eps (c |mdot0| zeta / m) lambda + lambda_m mdot
(NBODY's necessary conditions, ref. 12 of TN D-7543), checked by central differences of
H; the Jacobian against central differences of the right-hand side; the switching-function
rate (84) against a difference of kappa (47) along the flow.
"""

import math

import numpy as np
import pytest

from workbench.constants import MU_SUN
from workbench.kernels.dynamics import jacobian, kappa, kappa_dot, rhs
from workbench.kernels.layout import (IC, ILM, ILR, ILV, IM, IMD, IR, IV, NP, NY, P_COAST, P_MU,
                                      P_SOLAR, P_STEER, STEER_SPECIFIED)

AU = 1.495978730e11


def state(solar=False, rscale=1.0):
    y = np.zeros(NY)
    y[IR:IR + 3] = [1.1e11 * rscale, 0.4e11 * rscale, 0.05e11]
    y[IV:IV + 3] = [-9000.0, 31000.0, 700.0]
    y[IM] = 812.0
    y[ILV:ILV + 3] = [3.3, 4.4, 0.3]
    y[ILR:ILR + 3] = [1.07e-6, 3.7e-7, 2e-8]
    y[ILM] = 63.3
    y[IC] = 5000 * 9.80665
    y[IMD] = -4e-5
    p = np.zeros(NP)
    p[P_MU] = MU_SUN
    p[P_COAST] = 1.0
    p[P_SOLAR] = 1.0 if solar else 0.0
    return y, p


def hamiltonian(y, p, eps):
    """H of the optimal-control problem (with eps held fixed)."""
    from workbench.kernels.dynamics import power_ratio

    R, V, L, LR = y[IR:IR + 3], y[IV:IV + 3], y[ILV:ILV + 3], y[ILR:ILR + 3]
    r = np.linalg.norm(R)
    zeta, _ = power_ratio(r, p)
    lam = np.linalg.norm(L)
    gvec = -p[P_MU] * R / r**3
    acc = -eps * y[IC] * y[IMD] * zeta / y[IM]
    mdot = eps * y[IMD] * zeta
    return LR @ V + L @ gvec + acc * lam + y[ILM] * mdot


@pytest.mark.parametrize("solar,rscale", [(False, 1.0), (True, 1.0), (True, 0.6)])
@pytest.mark.parametrize("eps", [0.0, 1.0])
def test_adjoint_equations_are_minus_dH_dstate(solar, rscale, eps):
    y, p = state(solar, rscale)
    dy = np.zeros(NY)
    rhs(0.0, y, p, eps, 0, dy)
    for state_slot, adj_slot in [(IR + i, ILR + i) for i in range(3)] + \
                                [(IV + i, ILV + i) for i in range(3)] + [(IM, ILM)]:
        h = 1e-6 * max(abs(y[state_slot]), 1.0)
        yp, ym = y.copy(), y.copy()
        yp[state_slot] += h
        ym[state_slot] -= h
        dH = (hamiltonian(yp, p, eps) - hamiltonian(ym, p, eps)) / (2 * h)
        # tolerance: relative 1e-6 of the largest term of that adjoint rate
        scale = max(abs(dH), abs(dy[adj_slot]), 1e-30)
        assert dy[adj_slot] == pytest.approx(-dH, rel=2e-6, abs=1e-9 * scale)
    # and the state equations are +dH/d(adjoint)
    for state_slot, adj_slot in [(IR + i, ILR + i) for i in range(3)] + [(IM, ILM)]:
        h = 1e-6 * max(abs(y[adj_slot]), 1e-8)
        yp, ym = y.copy(), y.copy()
        yp[adj_slot] += h
        ym[adj_slot] -= h
        dH = (hamiltonian(yp, p, eps) - hamiltonian(ym, p, eps)) / (2 * h)
        assert dy[state_slot] == pytest.approx(dH, rel=1e-6, abs=1e-12)


@pytest.mark.parametrize("solar,rscale", [(False, 1.0), (True, 1.0), (True, 0.6)])
@pytest.mark.parametrize("eps", [0.0, 1.0])
def test_jacobian_against_finite_differences(solar, rscale, eps):
    y, p = state(solar, rscale)
    A = np.zeros((NY, NY))
    jacobian(y, p, eps, A)
    f0 = np.zeros(NY)
    rhs(0.0, y, p, eps, 0, f0)
    for j in range(NY):
        h = 1e-6 * max(abs(y[j]), 1e-12)
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        fp, fm = np.zeros(NY), np.zeros(NY)
        rhs(0.0, yp, p, eps, 0, fp)
        rhs(0.0, ym, p, eps, 0, fm)
        col = (fp - fm) / (2 * h)
        for i in range(NY):
            # each entry to 1e-5 of the row's natural size |f_i| / |y_j|
            size = max(abs(col[i]), abs(A[i, j]), abs(f0[i]) / max(abs(y[j]), 1e-300) * 1e-6, 1e-300)
            assert abs(A[i, j] - col[i]) <= 1e-5 * size, (i, j, A[i, j], col[i])


def test_kappa_rate_is_eq_84_along_the_flow():
    y, p = state()
    for eps in (0.0, 1.0):
        f = np.zeros(NY)
        rhs(0.0, y, p, eps, 0, f)
        h = 10.0
        d = (kappa(y + h * f) - kappa(y - h * f)) / (2 * h)
        assert kappa_dot(y) == pytest.approx(d, rel=1e-6)


def test_specified_thrust_is_along_velocity_for_alpha_zero():
    y, p = state()
    p[P_STEER] = STEER_SPECIFIED
    f = np.zeros(NY)
    rhs(0.0, y, p, 1.0, 0, f)
    g = -MU_SUN * y[IR:IR + 3] / np.linalg.norm(y[IR:IR + 3]) ** 3
    thrust = f[IV:IV + 3] - g
    v = y[IV:IV + 3]
    cosang = thrust @ v / (np.linalg.norm(thrust) * np.linalg.norm(v))
    assert math.degrees(math.acos(min(1.0, cosang))) < 1e-5  # acos amplifies round-off near 1
    # magnitude c |mdot0| / m (eq. 40)
    assert np.linalg.norm(thrust) == pytest.approx(y[IC] * -y[IMD] / y[IM], rel=1e-12)
