"""The generated right-hand side against the calculus it implements.

Truth here is the calculus itself:

* the adjoint equations are minus the state derivatives of the Hamiltonian
  H = Lambda_r.V + Lambda.a + lambda_m mdot at fixed control (NBODY's necessary
  conditions, ref. 12 of TN D-7543; eq. (46) for the point mass and the thrust), checked
  by central differences of H for every built-in force term alone and all combined, with
  the engine on and off, constant and solar power;
* the generated full Jacobian (the variational product applied to unit columns) equals
  central differences of the right-hand side, for the same structures;
* NBODY's reduced adjoints equal the adjoints of the same case without the Earth and air
  terms (l. 462).
"""

import numpy as np
import pytest

from differences import central_difference
from dyn_helpers import (ADJOINT_PAIRS, GEO, HELIO, HELIO_NBODY, IC, ILC, ILM, ILV, IM, IR, IV, NY, Stage,
                         adjoint_step, case_text, dH)

# H's derivatives are checked on the state slots; each with its adjoint slot and sign
PAIRS = ADJOINT_PAIRS + [(IC, ILC)]  # and lambda_c = -dH/dc

SOLAR = "  electric:\n    solar: true\n    tankage: 0.03\n"

STRUCTURES = [
    ("helio point mass", HELIO, (), ""),
    ("helio third body", HELIO, ("third-body",), ""),
    ("helio solar power", HELIO, (), SOLAR),
    ("helio solar, third body", HELIO, ("third-body",), SOLAR),
    ("helio n-body (DE421)", HELIO_NBODY, ("n-body",), ""),
    ("geo oblate", GEO, ("oblate-earth",), ""),
    ("geo air", GEO, ("earth-rotation", "aerodynamics"), ""),
    ("geo moon", GEO, ("third-body-geo",), ""),
    ("geo all", GEO, ("oblate-earth", "earth-rotation", "aerodynamics", "third-body-geo"), ""),
]


@pytest.mark.parametrize("label,base,forces,electric", STRUCTURES, ids=[s[0] for s in STRUCTURES])
@pytest.mark.parametrize("engine", [1, 0])
def test_adjoint_equations_are_minus_dH_dstate(label, base, forces, electric, engine):
    stage = Stage(case_text(base, forces, electric=electric))
    stage.d[stage.sd.structure.control.od] = engine  # the engine flag of the primer law
    y = stage.y.copy()
    y[ILC] = 0.3  # a nonzero lambda_c (it does not feed back)
    f = stage.rhs(y)
    for s_slot, a_slot in PAIRS:
        g = dH(stage, y, s_slot, adjoint_step(y, s_slot))
        scale = max(abs(g), abs(f[a_slot]), 1e-300)
        # central differences of H carry a relative error of about 1e-8 (step 1e-6)
        assert f[a_slot] == pytest.approx(-g, rel=1e-6, abs=1e-9 * scale), (label, s_slot)


@pytest.mark.parametrize("label,base,forces,electric", STRUCTURES, ids=[s[0] for s in STRUCTURES])
@pytest.mark.parametrize("engine", [1, 0])
def test_generated_jacobian_against_finite_differences(label, base, forces, electric, engine):
    stage = Stage(case_text(base, forces, electric=electric))
    stage.d[stage.sd.structure.control.od] = engine
    y = stage.y.copy()
    A = stage.jacobian(y)
    f0 = stage.rhs(y)
    for j in range(NY):
        h = 1e-6 * max(abs(y[j]), 1e-12)
        col = central_difference(stage.rhs, y, j, h)
        for i in range(NY):
            size = max(abs(col[i]), abs(A[i, j]), abs(f0[i]) / max(abs(y[j]), 1e-300) * 1e-6, 1e-300)
            # to 1e-5 of the entry's natural size |f_i| / |y_j| (the differences' own error)
            assert abs(A[i, j] - col[i]) <= 1e-5 * size, (label, i, j, A[i, j], col[i])


def test_nbody_adjoints_leave_out_the_earth_and_air_terms():
    """With ``adjoints: nbody`` the costate rates are those of the case without the oblate
    Earth, the air and the p A_e loss (l. 462), while the state rates keep every term."""
    full = Stage(case_text(GEO, ("oblate-earth", "earth-rotation", "aerodynamics"), adjoints="nbody"))
    bare = Stage(case_text(GEO, ("earth-rotation",), adjoints="full"))
    y = full.y.copy()
    f_full, f_bare = full.rhs(y), bare.rhs(y)
    assert np.allclose(f_full[ILV:ILM + 1], f_bare[ILV:ILM + 1], rtol=1e-14, atol=0)
    assert np.abs(f_full[IV:IV + 3] - f_bare[IV:IV + 3]).max() > 1e-3  # drag, J2 and p A_e are there
    # and the variational equations differentiate that rhs as it is
    A = full.jacobian(y)
    h = 1e-6 * abs(y[IR])
    col = central_difference(full.rhs, y, IR, h)
    assert np.allclose(A[:, IR], col, rtol=1e-5, atol=1e-9 * np.abs(col).max())


def test_fixed_angle_adjoints_hold_the_chosen_direction():
    """With a set of fixed angles the thrust is along the chosen T_i, and the mass adjoint
    follows H at that fixed direction: lambda_m' = -m' c (Lambda . T_i) / m^2 (NBODY used
    |Lambda|, which is the adjoint of the primer direction, not of T_i)."""
    fixed = "      alpha_reference: circumferential\n      fixed_angles: [0, 60, -60, 180]\n"
    stage = Stage(case_text(HELIO, (), fixed=fixed).replace("dimensions: 3", "dimensions: 2")
                  .replace("5.0e9 m", "0 m").replace("700 m/s", "0 m/s").replace(", 0.3]", ", 0]")
                  .replace("2e-8]", "0]"))
    y = stage.y.copy()
    f = stage.rhs(y)
    thrust = f[IV:IV + 3] - stage.rhs(np.where(np.arange(NY) == 15, 0.0, y))[IV:IV + 3]
    T = thrust / np.linalg.norm(thrust)
    mdot = f[IM]
    assert f[ILM] == pytest.approx(-mdot * y[14] * (y[ILV:ILV + 3] @ T) / y[IM] ** 2, rel=1e-12)
    assert abs(y[ILV:ILV + 3] @ T) < np.linalg.norm(y[ILV:ILV + 3])  # T_i is not the primer


def test_kappa_rate_is_eq_84_along_the_flow():
    from wb_builtin.controls.primer import kappa, kappa_dot

    stage = Stage(case_text(HELIO, ()))
    y = stage.y.copy()
    for engine in (0, 1):
        stage.d[stage.sd.structure.control.od] = engine
        f = stage.rhs(y)
        h = 10.0
        d = (kappa(y + h * f) - kappa(y - h * f)) / (2 * h)
        assert kappa_dot(y) == pytest.approx(d, rel=1e-6)


def test_variational_columns_need_no_allocation_and_match_the_jacobian():
    """S' = A S for k columns at once, against the full Jacobian times S."""
    stage = Stage(case_text(GEO, ("oblate-earth", "earth-rotation", "aerodynamics", "third-body-geo")))
    y = stage.y.copy()
    rng = np.random.default_rng(7)
    k = 4
    S = rng.standard_normal((NY, k)) * np.abs(y)[:, None]
    ye = np.concatenate([y, S.T.reshape(-1)])
    dye = stage.rhs(ye, k)
    A = stage.jacobian(y)
    assert np.allclose(dye[NY:].reshape(k, NY).T, A @ S, rtol=1e-12, atol=1e-12 * np.abs(A @ S).max())
