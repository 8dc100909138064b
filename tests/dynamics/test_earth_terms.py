"""The Earth and aerodynamic force terms in the generated right-hand side (eqs. (21)-(40)).

Truth: a finite difference of the printed potential (29) through the full rhs, hand
computations of eqs. (23)-(26), (32)-(39) from the 1962 atmosphere, and Example 4's
printed atmospheric-flight lines (TN D-7543 l. 2738-2750; the pressure and density there
match the 1962 standard to 7 figures, its speed of sound is 0.09 % above the standard's).
"""

import math

import numpy as np
import pytest

from dyn_helpers import Stage
from workbench import quantities as Q
from workbench.kernels.atmosphere1962 import atmosphere
from workbench.kernels.layout import IC, IM, IMD, IR, IV, NY, P_MU
from workbench.kernels.oblate_earth import AE, J2, J3, J4, MU_EARTH, OMEGA_EARTH, potential
from wb_builtin.forces.aerodynamics import mach_poly

G0 = 9.80665
EX4_CD0 = "[[0, 0.4, 0, 0.6], [1, 1.15306, -0.16326, 0.010204], [8, 0.5, 0, 0], [100]]"  # CD0C, l. 2571

CASE = """
name: earth terms
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: earth
FORCES
vehicle:
  aerodynamics:
    drag0: CD0
    drag_induced: [[0, 0.3, 0.0, 0.02], [12]]
    lift: [[0, 2.0, 0.1, -0.01], [12]]
  stages:
    - duration: 100 s
      mass: 9.0e5 kg
      isp: 425 s
      flow_rate: 6854.8022 kg/s
      steering: STEER
      alpha: ALPHA deg
      beta: BETA deg
      reference_area: REFA m^2
      exit_area: AEXIT m^2
initial_state:
  position: [6.41e6 m, 3.0e5 m, 2.0e5 m]
  velocity: [-150 m/s, 1400 m/s, 250 m/s]
"""
AIR = "    - use: earth-rotation\n    - use: aerodynamics\n"


def earth_case(forces=AIR, steer="specified", alpha=4.0, beta=20.0, refa=80.0, aexit=30.0, cd0=EX4_CD0):
    text = CASE.replace("FORCES\n", forces).replace("STEER", steer).replace("ALPHA", repr(alpha))
    text = text.replace("BETA", repr(beta)).replace("REFA", repr(refa)).replace("AEXIT", repr(aexit))
    return text.replace("CD0", cd0)


def state(r, v, m, isp=425.0, flow=6854.8022):
    y = np.zeros(NY)
    y[IR:IR + len(r)], y[IV:IV + len(v)] = r, v
    y[IM], y[IC], y[IMD] = m, isp * G0, -flow
    return y


def quantities(stage, y, names, t=0.0):
    c = stage.sd.summary(t, y, stage.p, stage.d)
    return {n: stage.sd.quantity(Q.get(n), t, y, stage.p, stage.d, c) for n in names}


def test_oblate_gradient_through_rhs_is_minus_grad_of_eq29():
    text = earth_case("    - use: oblate-earth\n", steer="none")
    for R in ([6.9e6, 1.2e6, 2.9e6], [1.1e6, -2.0e6, -6.6e6], [7.0e6, 0.0, 1.0]):
        y = state(R, [100.0, 7000.0, 300.0], 1000.0)
        stage = Stage(text, y)
        dy = stage.rhs(y)
        for i in range(3):
            h = 50.0  # m: round-off 1e-11, truncation 1e-11 of the gradient
            rp, rm = list(R), list(R)
            rp[i] += h
            rm[i] -= h
            du = (potential(*rp, MU_EARTH, AE, J2, J3, J4) - potential(*rm, MU_EARTH, AE, J2, J3, J4)) / (2 * h)
            assert dy[IV + i] == pytest.approx(-du, rel=1e-9, abs=1e-10)
        # the J terms are a small correction to the point mass (about J2 = 1e-3)
        g = -stage.p[P_MU] * np.array(R) / np.linalg.norm(R) ** 3
        assert 1e-5 < np.linalg.norm(dy[IV:IV + 3] - g) / np.linalg.norm(g) < 3e-3


def test_mach_tables_are_piecewise_quadratics_in_nbody_format():
    p = np.zeros(60)
    for base, words in ((0, [1, 0, 0.4, 0, 0.6, 1, 1.15306, -0.16326, 0.010204, 8, 0.5, 0, 0, 100]),
                        (20, [2, 0, 0.1, 0.2, 0.3, 2, 1.0, 0.0, 0.0, 5]), (40, [0])):
        p[base:base + len(words)] = words
    p[0] = 3
    for m, cd in ((0.0, 0.4), (0.5, 0.4 + 0.6 * 0.25), (1.0, 1.0), (3.0, 1.15306 - 0.16326 * 3 + 0.010204 * 9),
                  (8.0, 1.15306 - 0.16326 * 8 + 0.010204 * 64), (20.0, 0.5), (150.0, 0.5)):
        assert mach_poly(p, 0, m)[0] == pytest.approx(cd, rel=1e-12)
    # the pieces of Example 4 meet at M = 1 and 8 (1.000004 and 0.500036, inventory 4.4)
    assert mach_poly(p, 0, 1.0 + 1e-12)[0] == pytest.approx(1.000004, abs=1e-6)
    assert mach_poly(p, 0, 3.0)[1] == pytest.approx(-0.16326 + 2 * 0.010204 * 3, rel=1e-12)  # d/dM
    assert mach_poly(p, 20, 1.0)[0] == pytest.approx(0.1 + 0.2 + 0.3)
    assert mach_poly(p, 20, 4.0)[0] == 1.0
    assert mach_poly(p, 40, 3.0) == (0.0, 0.0)


def test_drag_lift_and_pressure_loss_against_a_hand_computation():
    """Eqs. (21), (23)-(26), (32)-(40) for a state with angle of attack, beta and rotation."""
    R = np.array([6.41e6, 3.0e5, 2.0e5])
    V = np.array([-150.0, 1400.0, 250.0])
    y = state(R, V, 9.0e5)
    stage = Stage(earth_case(), y)
    dy = stage.rhs(y)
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
    assert stage.sd.summary(0.0, y, stage.p, stage.d)[:3] == pytest.approx(T, abs=1e-14)
    cl = (2.0 + 0.1 * M - 0.01 * M**2) * math.sin(alpha)  # (26)
    cd = (1.15306 - 0.16326 * M + 0.010204 * M**2) + (0.3 + 0.02 * M**2) * cl**2  # (23)-(25)
    m = y[IM]
    D = -cd * q * 80.0 * Vr / vr  # (32)
    lift = cl * q * 80.0  # (38)
    L = lift * math.sin(beta) * Hr / np.linalg.norm(Hr) + lift * math.cos(beta) * B / np.linalg.norm(B)  # (39)
    a_thrust = (y[IC] * -y[IMD] - pres * 30.0) / m  # (21), (40)
    mu = stage.p[P_MU]  # Table I: mu_Sun / 332 945.6
    assert mu == pytest.approx(MU_EARTH, rel=1e-8)
    g = -mu * R / np.linalg.norm(R) ** 3
    expected = g + (D + L) / m + a_thrust * T
    assert dy[IV:IV + 3] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert L @ Vr == pytest.approx(0.0, abs=1e-6 * lift * vr)  # (37a)
    # the same numbers as quantities (events, reports)
    out = quantities(stage, y, ("mach", "dynamic_pressure", "drag_coefficient", "lift_coefficient",
                                "drag_acceleration", "lift_acceleration", "thrust_acceleration",
                                "angle_of_attack", "heating_rate", "axial_load"))
    assert out["mach"] == pytest.approx(M, rel=1e-13)
    assert out["dynamic_pressure"] == pytest.approx(q, rel=1e-13)
    assert out["drag_coefficient"] == pytest.approx(cd, rel=1e-12)
    assert out["lift_coefficient"] == pytest.approx(cl, rel=1e-12)
    assert out["drag_acceleration"] == pytest.approx(np.linalg.norm(D) / m, rel=1e-12)
    assert out["lift_acceleration"] == pytest.approx(lift / m, rel=1e-12)
    assert out["thrust_acceleration"] == pytest.approx(a_thrust, rel=1e-13)
    assert out["angle_of_attack"] == pytest.approx(alpha, rel=1e-9)
    assert out["heating_rate"] == pytest.approx(rho * vr**3 / m, rel=1e-13)
    assert out["axial_load"] == pytest.approx((a_thrust + (D + L) @ T / m) / G0, rel=1e-12)


def test_zero_angle_of_attack_thrust_follows_the_relative_velocity():
    """Specified alpha = 0 with a rotating atmosphere: T = V_r / |V_r| (eqs. (34), (43))."""
    y = state([6.4e6, 2.0e5, 0.0], [100.0, 600.0, 0.0], 1.5e6)
    stage = Stage(earth_case(alpha=0.0, beta=0.0), y)
    T = stage.sd.summary(0.0, y, stage.p, stage.d)[:3]
    Vr = y[IV:IV + 3] - OMEGA_EARTH * np.array([-y[IR + 1], y[IR], 0.0])
    assert T == pytest.approx(Vr / np.linalg.norm(Vr), abs=1e-15)
    still = Stage(earth_case(forces="    - use: aerodynamics\n", alpha=0.0, beta=0.0), y)
    T = still.sd.summary(0.0, y, still.p, still.d)[:3]
    assert T == pytest.approx(y[IV:IV + 3] / np.linalg.norm(y[IV:IV + 3]), abs=1e-15)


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
    text = earth_case(alpha=0.0, beta=0.0, refa=100.0, aexit=40.0).replace("dimensions: 3", "dimensions: 2")
    text = text.replace("[6.41e6 m, 3.0e5 m, 2.0e5 m]", "[6.41e6 m, 3.0e5 m, 0 m]")
    text = text.replace("[-150 m/s, 1400 m/s, 250 m/s]", "[-150 m/s, 1400 m/s, 0 m/s]")
    text = text.replace("    drag_induced: [[0, 0.3, 0.0, 0.02], [12]]\n    lift: [[0, 2.0, 0.1, -0.01], [12]]\n", "")
    y = state(R + (0.0,), V + (0.0,), m)
    stage = Stage(text, y)
    out = quantities(stage, y, ("altitude", "relative_speed", "relative_path_angle", "dynamic_pressure",
                                "heating_rate", "thrust_acceleration", "mach", "drag_coefficient",
                                "drag_acceleration", "axial_load"), t=20.0)
    assert out["altitude"] == pytest.approx(printed["ALT"], abs=0.1)  # X, Y printed to 0.1 m
    assert out["relative_speed"] == pytest.approx(printed["VR"], rel=2e-6)
    assert math.degrees(out["relative_path_angle"]) == pytest.approx(printed["RPATH"], abs=2e-4)
    assert out["dynamic_pressure"] == pytest.approx(printed["Q"], rel=2e-5)
    assert out["heating_rate"] == pytest.approx(printed["HEAT"], rel=2e-5)
    assert out["thrust_acceleration"] == pytest.approx(printed["PUSH"], rel=1e-6)
    # NBODY's speed of sound is 0.09 % above the 1962 standard's: Mach and (slightly) C_D differ
    assert out["mach"] == pytest.approx(printed["MACH"], rel=1.2e-3)
    assert out["drag_coefficient"] == pytest.approx(0.4 + 0.6 * out["mach"] ** 2, rel=1e-13)
    assert out["drag_acceleration"] == pytest.approx(printed["DRAG"], rel=2e-3)
    assert out["axial_load"] == pytest.approx(printed["G"], rel=2e-4)
