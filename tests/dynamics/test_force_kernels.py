"""Each plugin kernel's derivatives against central differences of the kernel itself.

For every built-in force term (point mass, J2-J4, drag and lift through the 1962
atmosphere with rotation, the p A_e loss, a third body): the Jacobian over (R, V, m, u)
against differences of the acceleration; where the term has them, the Hessian of
lambda . a against differences of the Jacobian and the adjoint fast path against
J^T lambda. For the propulsion models (constant and solar power): the thrust gradient and
Hessian. For the primer law: the direction Jacobian. Tolerances are relative to each
column's size; central differences with a 1e-6 relative step carry about 1e-9.
"""

import numpy as np
import pytest

from differences import central_difference
from dyn_helpers import GEO, HELIO, Stage, case_text
from workbench.kernels.layout import IC, IM, IMD, IR, IV

GEO_ALL = ("oblate-earth", "earth-rotation", "aerodynamics", "third-body-geo")


def _services(stage, pl, y):
    out = []
    for name in pl.c.kernels.services:
        svc = pl.c.services[name]
        spl = next(x for x in stage.sd.structure.services if x.c is svc)
        out.append(svc.kernels.evaluate(0.0, y, stage.p, spl.o))
    return out


def _forces():
    geo = Stage(case_text(GEO, GEO_ALL))
    helio = Stage(case_text(HELIO, ("third-body",)))
    return [(stage, pl) for stage in (geo, helio) for pl in stage.sd.structure.forces]


FORCES = _forces()
IDS = [f"{pl.c.label or pl.c.name}@{stage.case.name}" for stage, pl in FORCES]
U = (0.36, 0.48, 0.8)  # a unit thrust direction off V_r: lift and induced drag are on


def _z_step(y, z):
    if z >= 7:
        return 1e-6
    return 1e-6 * max(abs(y[z]), 1e-3 * np.linalg.norm(y[3 * (z // 3):3 * (z // 3) + 3]) if z < 6 else abs(y[z]))


def _perturbed(y, u, z, h):
    yp, up = y.copy(), list(u)
    if z < 7:
        yp[z] += h
    else:
        up[z - 7] += h
    return yp, tuple(up)


@pytest.mark.parametrize("stage,pl", FORCES, ids=IDS)
def test_jacobian_equals_differences_of_the_acceleration(stage, pl):
    k = pl.c.kernels
    y, p, d = stage.y.copy(), stage.p, stage.d

    def acc(yy, uu):
        return np.array(k.acceleration(0.0, yy, uu, p, pl.o, d, pl.od, *_services(stage, pl, yy)))

    J = np.zeros((3, 10))
    assert k.jacobian is not None, "every built-in force term has an analytic Jacobian"
    k.jacobian(0.0, y, U, p, pl.o, d, pl.od, *_services(stage, pl, y), J)
    for z in range(10):
        h = _z_step(y, z)
        col = (acc(*_perturbed(y, U, z, h)) - acc(*_perturbed(y, U, z, -h))) / (2 * h)
        size = max(np.abs(col).max(), np.abs(J[:, z]).max(), 1e-300)
        assert np.abs(J[:, z] - col).max() <= 1e-6 * size + 1e-15, (z, J[:, z], col)


@pytest.mark.parametrize("stage,pl", [f for f in FORCES if f[1].c.kernels.hessian is not None],
                         ids=[i for i, f in zip(IDS, FORCES) if f[1].c.kernels.hessian is not None])
def test_hessian_and_adjoint_fast_path_against_the_jacobian(stage, pl):
    k = pl.c.kernels
    y, p, d = stage.y.copy(), stage.p, stage.d
    lam = (0.7, -1.3, 0.4)

    def jt_lam(yy, uu):
        J = np.zeros((3, 10))
        k.jacobian(0.0, yy, uu, p, pl.o, d, pl.od, *_services(stage, pl, yy), J)
        return np.array(lam) @ J

    H = np.zeros((10, 10))
    k.hessian(0.0, y, U, lam, p, pl.o, d, pl.od, *_services(stage, pl, y), H)
    for z in range(10):
        h = _z_step(y, z)
        col = (jt_lam(*_perturbed(y, U, z, h)) - jt_lam(*_perturbed(y, U, z, -h))) / (2 * h)
        size = max(np.abs(col).max(), np.abs(H[:, z]).max(), 1e-300)
        assert np.abs(H[:, z] - col).max() <= 1e-6 * size + 1e-20, z
    if k.vjp is not None:
        v = np.array(k.vjp(0.0, y, U, lam, p, pl.o, d, pl.od, *_services(stage, pl, y)))
        assert v == pytest.approx(jt_lam(y, U)[:7], rel=1e-13, abs=1e-30)


@pytest.mark.parametrize("electric", ["", "  electric:\n    solar: true\n"], ids=["constant power", "solar power"])
@pytest.mark.parametrize("scale", [1.0, 0.5], ids=["1 AU", "0.5 AU"])
def test_propulsion_gradient_hessian_and_fast_path(electric, scale):
    stage = Stage(case_text(HELIO, (), electric=electric))
    pl = stage.sd.structure.propulsion
    k = pl.c.kernels
    y, p, d = stage.y.copy(), stage.p, stage.d
    y[IR:IR + 3] *= scale * 1.496e11 / np.linalg.norm(y[IR:IR + 3])
    stage.m.initialize(0.0, y, p, d)  # the power zone of this radius
    slots = (IR, IR + 1, IR + 2, IV, IV + 1, IV + 2, IM, IC, IMD)
    wf, wm = 0.8, -2.5

    def thrust(yy):
        return np.array(k.thrust(0.0, yy, p, pl.o, d, pl.od))

    def weighted_grad(yy):
        G = np.zeros((2, 9))
        k.jacobian(0.0, yy, p, pl.o, d, pl.od, G)
        return wf * G[0] + wm * G[1]

    G = np.zeros((2, 9))
    k.jacobian(0.0, y, p, pl.o, d, pl.od, G)
    H = np.zeros((9, 9))
    k.hessian(0.0, y, p, pl.o, d, pl.od, wf, wm, H)
    for q, slot in enumerate(slots):
        h = 1e-6 * max(abs(y[slot]), 1e-3 * np.linalg.norm(y[IR:IR + 3]) if slot < 3 else 1e-30)
        col = central_difference(thrust, y, slot, h)
        assert G[:, q] == pytest.approx(col, rel=1e-6, abs=1e-9 * np.abs(G).max()), q
        hcol = central_difference(weighted_grad, y, slot, h)
        assert H[:, q] == pytest.approx(hcol, rel=1e-5, abs=1e-7 * np.abs(H).max() + 1e-300), q
    assert np.array(k.vjp(0.0, y, p, pl.o, d, pl.od, wf, wm)) == pytest.approx(wf * G[0] + wm * G[1], rel=1e-13)


def test_primer_direction_jacobian():
    stage = Stage(case_text(HELIO, ()))
    pl = stage.sd.structure.control
    k = pl.c.kernels
    y, p, d = stage.y.copy(), stage.p, stage.d
    U_ = np.zeros((3, 9))
    k.direction_jacobian(0.0, y, p, pl.o, d, pl.od, U_)
    for c, slot in enumerate((0, 1, 2, 3, 4, 5, 7, 8, 9)):
        h = 1e-7 * max(abs(y[slot]), 1e-3 * np.linalg.norm(y[3 * (slot // 3):3 * (slot // 3) + 3])
                       if slot < 6 else np.linalg.norm(y[7:10]))
        yp, ym = y.copy(), y.copy()
        yp[slot] += h
        ym[slot] -= h
        col = (np.array(k.direction(0.0, yp, p, pl.o, d, pl.od)) - np.array(k.direction(0.0, ym, p, pl.o, d, pl.od))) \
            / (2 * h)
        assert U_[:, c] == pytest.approx(col, abs=1e-8 * max(np.abs(U_).max(), 1e-30)), c


