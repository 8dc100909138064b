"""MAESTRO's closed-form finite burn (MCBURN, KBURN = 6) and burn time (BURND), CR-132910
l. 2541-2611, 4360-4520, against the integrals they stand for (scipy's adaptive quadrature)
and against a thrusting flight integrated by scipy's DOP853."""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from workbench import finite_burn as fb

G0 = 9.80665
M0, ISP = 500.0, 300.0  # kg, s: a small midcourse motor
C = G0 * ISP


def exact(t_b, m0, mdot0, mddot):
    """dv, |dR|, |integral of dR| by adaptive quadrature of eqs. (13), (14), (21)."""
    def ln_ratio(t):
        return math.log(fb.mass(t, m0, mdot0, mddot) / m0)
    dv = -C * ln_ratio(t_b)
    dr = -C * quad(ln_ratio, 0, t_b, epsabs=0, epsrel=1e-13)[0]
    dri = -C * quad(lambda t: (t_b - t) * ln_ratio(t), 0, t_b, epsabs=0, epsrel=1e-13)[0]
    return dv, dr, dri


@pytest.mark.parametrize("mdot0, mddot", [
    (0.5, -1.0e-3),   # falling flow, a^2 = -2 mddot m0 - mdot0^2 = 0.75 > 0: tan^-1 form of eq. (19)
    (0.5, -1.0e-4),   # falling flow, a^2 < 0: the tanh^-1 continuation
    (0.5, 2.0e-3),    # rising flow
    (0.5, 1.0e-9),    # the constant-flow regime (quadrature inside the library)
])
def test_closed_form_increments_equal_their_integrals(mdot0, mddot):
    t_b = 120.0
    inc = fb.increments([0.0, 0.0, 2.0], t_b, M0, C, mdot0, mddot)
    dv, dr, dri = exact(t_b, M0, mdot0, mddot)
    assert np.allclose(inc.dv, [0, 0, dv], rtol=0, atol=1e-9)  # m/s
    assert abs(inc.dr[2] - dr) < 1e-9 * dr  # m: eq. (19) as printed
    assert abs(inc.dr_integral[2] - dri) < 1e-9 * dri  # m s: eq. (22) with dR(t_b) for "dr(t_b)/dv dV"
    assert inc.mass_final == pytest.approx(M0 - mdot0 * t_b - 0.5 * mddot * t_b**2, abs=1e-12)


def test_constant_flow_limit_of_eq_19_is_eq_20():
    t_b, mdot = 90.0, 0.4
    m_b = M0 - mdot * t_b
    dv = -C * math.log(m_b / M0)
    eq20 = fb.constant_flow_dr(dv, t_b, C, m_b, mdot)
    for mddot in (-1e-5, 1e-5):  # |mddot| t_b / mdot0 = 2e-3: the closed form itself
        near = fb.increments([1, 0, 0], t_b, M0, C, mdot, mddot).dr[0]
        assert abs(near - eq20) < 1e-3 * eq20  # the O(mddot) change: 0.1 % of |dR|
    assert abs(fb.increments([1, 0, 0], t_b, M0, C, mdot, 0.0).dr[0] - eq20) < 1e-9 * eq20


def test_burn_time_inverts_the_mass_law():
    for mddot in (0.0, -5e-4, 1e-3):
        t_b = fb.burn_time(100.0, M0, C, 0.5, mddot)
        spent = M0 - fb.mass(t_b, M0, 0.5, mddot)
        assert abs(-C * math.log(1 - spent / M0) - 100.0) < 1e-9  # m/s
    # tabulated flow: 0.5 kg/s falling to 0.3 kg/s over 100 s, then constant
    t_tab = fb.burn_time_table(60.0, M0, C, [0, 100, 400], [0.5, 0.3, 0.3])
    fuel = M0 * -math.expm1(-60.0 / C)
    flow = np.interp
    spent = quad(lambda t: flow(t, [0, 100, 400], [0.5, 0.3, 0.3]), 0, t_tab, points=[100])[0]
    assert abs(spent - fuel) < 1e-9  # kg
    with pytest.raises(ValueError, match="flow falls to zero"):
        fb.burn_time(200.0, M0, C, 0.5, -1e-2)
    with pytest.raises(ValueError, match="less than"):
        fb.burn_time_table(2000.0, M0, C, [0, 10], [0.5, 0.5])


MU_MOON = 4.9028e12


def _flight(r0, v0, t, thrust=None):
    def f(tt, y):
        r = y[:3]
        a = -MU_MOON * r / np.linalg.norm(r) ** 3
        if thrust is not None:
            a = a + thrust(tt, y[6]) / y[6]
        mdot = 0.0 if thrust is None else thrust.mdot(tt)
        return np.concatenate([y[3:6], a, [-mdot]])
    sol = solve_ivp(f, (0, t), np.concatenate([r0, v0, [M0]]), method="DOP853", rtol=1e-12, atol=1e-9)
    return sol.y[:3, -1], sol.y[3:6, -1]


def test_superposed_burn_against_an_integrated_finite_burn():
    """A 54 s, 30 m/s burn (flow 0.1 kg/s falling by 2e-4 kg/s^2) in a 2838 km lunar orbit:
    the closed form superposed on the coast, with and without the gravity correction,
    against the integrated burn. Measured: position 0.048 m off; velocity 3.6e-3 m/s off
    without the correction, 1.5e-4 m/s with it."""
    r0 = np.array([2.838e6, 0.0, 0.0])
    v0 = np.array([0.0, math.sqrt(MU_MOON / 2.838e6), 0.0])
    u = np.array([0.3, 0.8, 0.52])
    u /= np.linalg.norm(u)
    mdot0, mddot = 0.1, -2.0e-4
    t_b = fb.burn_time(30.0, M0, C, mdot0, mddot)

    class Thrust:
        def mdot(self, t):
            return mdot0 + mddot * t

        def __call__(self, t, m):
            return C * self.mdot(t) * u

    r_int, v_int = _flight(r0, v0, t_b, Thrust())
    r_coast, v_coast = _flight(r0, v0, t_b)
    inc = fb.increments(u, t_b, M0, C, mdot0, mddot)
    r_cf, v_cf = r_coast + inc.dr, v_coast + inc.dv
    ddv = fb.gravity_correction(MU_MOON, r0, inc.dr_integral)
    plain, corrected = np.linalg.norm(v_cf - v_int), np.linalg.norm(v_cf + ddv - v_int)
    assert np.linalg.norm(r_cf - r_int) < 0.1  # m (the gravity gradient acting on dR)
    assert corrected < 0.1 * plain  # eq. (21) removes most of the velocity error
    assert corrected < 5e-4  # m/s
