"""Earth and aerodynamic terms of the compiled right-hand side (eqs. (21)-(40)).

Truth: a finite difference of the printed potential (29) through the full rhs, hand
computations of eqs. (23)-(26), (32)-(39) from the 1962 atmosphere, and Example 4's
printed atmospheric-flight lines (TN D-7543 l. 2738-2750; the pressure and density there
match the 1962 standard to 7 figures, its speed of sound is 0.09 % above the standard's).
"""

import math

import numpy as np
import pytest

from workbench.kernels import earth_forces as EF
from workbench.kernels import trajectory_quantities as TQ
from workbench.kernels.atmosphere1962 import atmosphere
from workbench.kernels.dynamics import rhs, thrust_direction
from workbench.kernels.layout import (
    IC, IM, IMD, IR, IV, MACH_TABLE_LEN, NP, NY, P_AE, P_AEXIT, P_ALPHA, P_ATMOS, P_BETA, P_EARTH, P_J2,
    P_J3, P_J4, P_MACH_TABLES, P_MU, P_OBLATE, P_OMEGA, P_RBODY, P_REFA, P_STEER, STEER_NONE,
    STEER_SPECIFIED, TABLE_CD0, TABLE_CDI, TABLE_CL,
)
from workbench.kernels.oblate_earth import AE, J2, J3, J4, MU_EARTH, OMEGA_EARTH, potential

G0 = 9.80665
EX4_CD0 = [0, 0.4, 0, 0.6, 1, 1.15306, -0.16326, 0.010204, 8, 0.5, 0, 0, 100]  # CD0C, l. 2571


def params(steer=STEER_SPECIFIED, tables=(EX4_CD0, (), ())):
    p = np.zeros(NP)
    p[P_MU], p[P_RBODY], p[P_STEER] = MU_EARTH, AE, steer
    p[P_EARTH], p[P_ATMOS], p[P_OMEGA] = 1.0, EF.ATM_US1962, OMEGA_EARTH
    for k, words in enumerate(tables):
        base = P_MACH_TABLES + k * MACH_TABLE_LEN
        p[base] = (len(words) - 1) // 4 if words else 0
        p[base + 1:base + 1 + len(words)] = words
    return p


def state(r, v, m, isp=425.0, flow=6854.8022):
    y = np.zeros(NY)
    y[IR:IR + len(r)], y[IV:IV + len(v)] = r, v
    y[IM], y[IC], y[IMD] = m, isp * G0, -flow
    return y


def test_oblate_gradient_through_rhs_is_minus_grad_of_eq29():
    p = np.zeros(NP)
    p[P_MU], p[P_STEER], p[P_EARTH], p[P_OBLATE] = MU_EARTH, STEER_NONE, 1.0, 1.0
    p[P_AE], p[P_J2], p[P_J3], p[P_J4] = AE, J2, J3, J4
    for R in ([6.9e6, 1.2e6, 2.9e6], [1.1e6, -2.0e6, -6.6e6], [7.0e6, 0.0, 1.0]):
        y = state(R, [100.0, 7000.0, 300.0], 1000.0)
        dy = np.zeros(NY)
        rhs(0.0, y, p, 1.0, 0, dy)
        for i in range(3):
            h = 50.0  # m: round-off 1e-11, truncation 1e-11 of the gradient
            rp, rm = list(R), list(R)
            rp[i] += h
            rm[i] -= h
            du = (potential(*rp, MU_EARTH, AE, J2, J3, J4) - potential(*rm, MU_EARTH, AE, J2, J3, J4)) / (2 * h)
            assert dy[IV + i] == pytest.approx(-du, rel=1e-9, abs=1e-10)
        # the J terms are a small correction to the point mass (about J2 = 1e-3)
        g = -MU_EARTH * np.array(R) / np.linalg.norm(R) ** 3
        assert 1e-5 < np.linalg.norm(dy[IV:IV + 3] - g) / np.linalg.norm(g) < 3e-3


def test_heliocentric_parameters_leave_the_rhs_unchanged():
    """P_EARTH = 0: the Earth terms are skipped (a stray atmosphere slot does nothing)."""
    p = params()
    p[P_EARTH] = 0.0
    p[P_OMEGA] = 0.0
    p[P_REFA] = 100.0
    y = state([6.4e6, 1e5, 0.0], [300.0, 800.0, 0.0], 1.5e6)
    dy = np.zeros(NY)
    rhs(0.0, y, p, 1.0, 0, dy)
    V = y[IV:IV + 3]
    a_thrust = dy[IV:IV + 3] + MU_EARTH * y[IR:IR + 3] / np.linalg.norm(y[IR:IR + 3]) ** 3
    assert np.linalg.norm(a_thrust) == pytest.approx(y[IC] * -y[IMD] / y[IM], rel=1e-12)
    assert np.cross(a_thrust, V) == pytest.approx(np.zeros(3), abs=1e-9)


def test_mach_tables_are_piecewise_quadratics_in_nbody_format():
    p = params(tables=(EX4_CD0, [0, 0.1, 0.2, 0.3, 2, 1.0, 0.0, 0.0, 5], [0, 1.5, 0, 0, 10]))
    for m, cd in ((0.0, 0.4), (0.5, 0.4 + 0.6 * 0.25), (1.0, 1.0), (3.0, 1.15306 - 0.16326 * 3 + 0.010204 * 9),
                  (8.0, 1.15306 - 0.16326 * 8 + 0.010204 * 64), (20.0, 0.5), (150.0, 0.5)):
        assert EF.mach_table(p, TABLE_CD0, m) == pytest.approx(cd, rel=1e-12)
    # the pieces of Example 4 meet at M = 1 and 8 (1.000004 and 0.500036, inventory 4.4)
    assert EF.mach_table(p, TABLE_CD0, 1.0 + 1e-12) == pytest.approx(1.000004, abs=1e-6)
    assert EF.mach_table(p, TABLE_CDI, 1.0) == pytest.approx(0.1 + 0.2 + 0.3)
    assert EF.mach_table(p, TABLE_CDI, 4.0) == 1.0
    assert EF.mach_table(p, TABLE_CL, 3.0) == 1.5
    assert EF.mach_table(params(tables=((), (), ())), TABLE_CD0, 3.0) == 0.0


def test_drag_lift_and_pressure_loss_against_a_hand_computation():
    """Eqs. (21), (23)-(26), (32)-(40) for a state with angle of attack, beta and rotation."""
    cl_table = [0, 2.0, 0.1, -0.01, 12]
    cdi_table = [0, 0.3, 0.0, 0.02, 12]
    p = params(tables=(EX4_CD0, cdi_table, cl_table))
    p[P_REFA], p[P_AEXIT] = 80.0, 30.0
    p[P_ALPHA], p[P_BETA] = math.radians(4.0), math.radians(20.0)
    R = np.array([6.41e6, 3.0e5, 2.0e5])
    V = np.array([-150.0, 1400.0, 250.0])
    y = state(R, V, 9.0e5)
    dy = np.zeros(NY)
    rhs(0.0, y, p, 1.0, 0, dy)
    # by hand
    Vr = V - OMEGA_EARTH * np.array([-R[1], R[0], 0.0])  # (34)
    vr = np.linalg.norm(Vr)
    alt = np.linalg.norm(R) - AE
    _, pres, rho, a = atmosphere(alt)
    M = vr / a
    q = 0.5 * rho * vr**2  # (33)
    alpha, beta = math.radians(4.0), math.radians(20.0)
    Hr = np.cross(R, Vr)  # (35)
    B = np.cross(Vr, Hr)  # (36)
    T = (math.cos(alpha) * Vr / vr + math.sin(alpha) * math.sin(beta) * Hr / np.linalg.norm(Hr)
         + math.sin(alpha) * math.cos(beta) * B / np.linalg.norm(B))  # (43)
    assert np.array(thrust_direction(y, p)) == pytest.approx(T, abs=1e-14)
    cl = (2.0 + 0.1 * M - 0.01 * M**2) * math.sin(alpha)  # (26)
    cd = (1.15306 - 0.16326 * M + 0.010204 * M**2) + (0.3 + 0.02 * M**2) * cl**2  # (23)-(25)
    m = y[IM]
    D = -cd * q * 80.0 * Vr / vr  # (32)
    lift = cl * q * 80.0  # (38)
    L = lift * math.sin(beta) * Hr / np.linalg.norm(Hr) + lift * math.cos(beta) * B / np.linalg.norm(B)  # (39)
    a_thrust = (y[IC] * -y[IMD] - pres * 30.0) / m  # (21), (40)
    g = -MU_EARTH * R / np.linalg.norm(R) ** 3
    expected = g + (D + L) / m + a_thrust * T
    assert dy[IV:IV + 3] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert L @ Vr == pytest.approx(0.0, abs=1e-6 * lift * vr)  # (37a)
    # the same numbers as quantities (events, reports)
    out = np.empty(EF.N_FLIGHT_DATA)
    TQ.flight_values(0.0, y, p, 1.0, out)
    assert out[EF.FD_MACH] == pytest.approx(M, rel=1e-13)
    assert out[EF.FD_Q] == pytest.approx(q, rel=1e-13)
    assert out[EF.FD_CD] == pytest.approx(cd, rel=1e-12)
    assert out[EF.FD_CL] == pytest.approx(cl, rel=1e-12)
    assert out[EF.FD_DRAG] == pytest.approx(np.linalg.norm(D) / m, rel=1e-12)
    assert out[EF.FD_LIFT] == pytest.approx(lift / m, rel=1e-12)
    assert out[EF.FD_PUSH] == pytest.approx(a_thrust, rel=1e-13)
    assert out[EF.FD_ALPHA] == pytest.approx(alpha, rel=1e-9)
    assert out[EF.FD_HEAT] == pytest.approx(rho * vr**3 / m, rel=1e-13)
    assert out[EF.FD_GLOAD] == pytest.approx((a_thrust + (D + L) @ T / m) / G0, rel=1e-12)


def test_zero_angle_of_attack_thrust_follows_the_relative_velocity():
    """Specified alpha = 0 with a rotating atmosphere: T = V_r / |V_r| (eqs. (34), (43))."""
    p = params()
    y = state([6.4e6, 2.0e5, 0.0], [100.0, 600.0, 0.0], 1.5e6)
    T = np.array(thrust_direction(y, p))
    Vr = y[IV:IV + 3] - OMEGA_EARTH * np.array([-y[IR + 1], y[IR], 0.0])
    assert T == pytest.approx(Vr / np.linalg.norm(Vr), abs=1e-15)
    p[P_OMEGA] = 0.0
    assert np.array(thrust_direction(y, p)) == pytest.approx(y[IV:IV + 3] / np.linalg.norm(y[IV:IV + 3]), abs=1e-15)


@pytest.mark.parametrize("line, R, V, m, printed", [
    # Example 4, final trajectory: t = 20 s (l. 2738-2743; VX OCR'd 57.276726 for 57.376726)
    (2738, (6378713.7, 9302.8701), (57.376726, 465.87206), 1862904.0,
     dict(VR=58.059676, RPATH=89.364269, DRAG=4.3850194e-2, G=1.3518681, PUSH=13.301148,
          ALT=560.4375, Q=1955.8770, HEAT=0.1219146, MACH=0.1715502)),
    # t = 65.247620 s (l. 2745-2750)
    (2745, (6385778.2, 31454.266), (273.04018, 546.31761), 1552740.5,
     dict(VR=286.90530, RPATH=73.954230, DRAG=1.3212091, G=1.6436605, PUSH=17.440013,
          ALT=7695.6250, Q=22419.941, HEAT=8.2852222, MACH=0.9264910)),
])
def test_example4_printed_atmospheric_lines(line, R, V, m, printed):
    p = params()
    p[P_REFA], p[P_AEXIT] = 100.0, 40.0
    y = state(R + (0.0,), V + (0.0,), m)
    out = np.empty(EF.N_FLIGHT_DATA)
    TQ.flight_values(20.0, y, p, 1.0, out)
    assert out[EF.FD_ALT] == pytest.approx(printed["ALT"], abs=0.1)  # X, Y printed to 0.1 m
    assert out[EF.FD_VR] == pytest.approx(printed["VR"], rel=2e-6)
    assert math.degrees(out[EF.FD_RGAMMA]) == pytest.approx(printed["RPATH"], abs=2e-4)
    assert out[EF.FD_Q] == pytest.approx(printed["Q"], rel=2e-5)
    assert out[EF.FD_HEAT] == pytest.approx(printed["HEAT"], rel=2e-5)
    assert out[EF.FD_PUSH] == pytest.approx(printed["PUSH"], rel=1e-6)
    # NBODY's speed of sound is 0.09 % above the 1962 standard's: Mach and (slightly) C_D differ
    assert out[EF.FD_MACH] == pytest.approx(printed["MACH"], rel=1.2e-3)
    assert out[EF.FD_CD] == pytest.approx(0.4 + 0.6 * out[EF.FD_MACH] ** 2, rel=1e-13)
    assert out[EF.FD_DRAG] == pytest.approx(printed["DRAG"], rel=2e-3)
    assert out[EF.FD_GLOAD] == pytest.approx(printed["G"], rel=2e-4)
