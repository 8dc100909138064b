"""Dispersions (MAESTRO's COVERT, BIGMAT, MONTE's execution errors, PRX, BELL): sample
statistics against the inputs they are drawn from (tolerances of five standard errors of
the estimators), the normal quantiles against their tabulated values, and the linear
propagation against Monte Carlo on a nonlinear target map."""

import math

import numpy as np
import pytest

from workbench import dispersions as dp

MU_EARTH = 3.986004418e14


def _covariance():
    rng = np.random.default_rng(5)
    a = rng.normal(size=(6, 6)) * np.array([1e3, 1e3, 1e3, 1.0, 1.0, 1.0])  # m and m/s scales
    return a @ a.T / 6


def test_terms_build_the_symmetric_matrix():
    c = _covariance()
    terms = c[np.triu_indices(6)]
    assert np.array_equal(dp.covariance_from_terms(terms), c)
    with pytest.raises(ValueError, match="21"):
        dp.covariance_from_terms(terms[:20])


def test_sample_mean_and_covariance_converge_to_the_input():
    c = _covariance()
    mean = np.array([7.0e6, 0, 0, 0, 7.5e3, 0])
    n = 200_000
    x = dp.sample_states(mean, c, n, np.random.default_rng(11))
    se_mean = np.sqrt(np.diag(c) / n)
    assert np.all(np.abs(x.mean(axis=0) - mean) < 5 * se_mean)
    s = np.cov(x, rowvar=False)
    se_cov = np.sqrt((np.outer(np.diag(c), np.diag(c)) + c * c) / n)
    assert np.all(np.abs(s - c) < 5 * se_cov)
    with pytest.raises(ValueError, match="positive semi-definite"):
        dp.sample_states(mean, -c, 10, np.random.default_rng(0))


def test_local_tangent_plane_covariance():
    r = np.array([6.0e6, 2.0e6, 1.0e6])
    v = np.array([-2.0e3, 7.0e3, 1.0e3])
    m = dp.local_tangent_frame(r, v)
    assert np.allclose(m.T @ m, np.eye(3), atol=1e-15)
    assert np.allclose(m[:, 0], r / np.linalg.norm(r)) and m[:, 1] @ v > 0  # along the motion
    ltp = np.diag([100.0**2, 300.0**2, 50.0**2, 0.1**2, 0.3**2, 0.05**2])
    q = dp.inertial_covariance(ltp, r, v)
    rh = r / np.linalg.norm(r)
    h = np.cross(r, v)
    hh = h / np.linalg.norm(h)
    assert rh @ q[:3, :3] @ rh == pytest.approx(100.0**2, rel=1e-12)  # radial variance
    assert hh @ q[3:, 3:] @ hh == pytest.approx(0.05**2, rel=1e-12)  # cross-track velocity
    assert np.trace(q) == pytest.approx(np.trace(ltp), rel=1e-12)


def test_prx_is_the_normal_quantile():
    assert abs(dp.prx(95.0) - 1.959964) < 1e-6  # the figure; tables: 1.959964
    assert abs(dp.prx(99.0) - 2.575829) < 1e-6
    assert abs(dp.prx(100 * math.erf(1 / math.sqrt(2))) - 1.0) < 1e-12
    with pytest.raises(ValueError, match="between 0 and 100"):
        dp.prx(100.0)


def test_execution_errors_have_the_modelled_statistics():
    dv = np.array([3.0, -4.0, 12.0])  # m/s, 13 m/s
    v = 13.0
    sv, sa = 0.01, math.radians(1.0)
    n = 200_000
    x = dp.execution_errors(dv, sv, sa, np.random.default_rng(2), n)
    mag = np.linalg.norm(x, axis=1)
    sd = math.sqrt((sv * v) ** 2 + dp.RESOLUTION**2 / 12)
    assert abs(mag.mean() - v) < 5 * sd / math.sqrt(n)
    assert abs(mag.std() - sd) < 0.01 * sd
    # the pointing error is Rayleigh with scale sigma_a: mean sigma_a sqrt(pi / 2)
    ang = np.arccos(np.clip(x @ dv / (mag * v), -1, 1))
    assert abs(ang.mean() - sa * math.sqrt(math.pi / 2)) < 0.01 * sa


def test_bell_against_monte_carlo():
    """Small errors of a 20 m/s burn at perigee of a 7000 km orbit: the dispersion of the
    apogee radius and of the inclination by BELL's linear propagation and by 50 000 samples."""
    r0 = np.array([7.0e6, 0.0, 0.0])
    v0 = np.array([0.0, 7.2e3, 1.0e3])
    dv = np.array([2.0, 19.8, 2.5])

    def targets(burn):
        v = v0 + burn
        h = np.cross(r0, v)
        energy = v @ v / 2 - MU_EARTH / np.linalg.norm(r0)
        a = -MU_EARTH / (2 * energy)
        e = math.sqrt(max(0.0, 1 + 2 * energy * (h @ h) / MU_EARTH**2))
        return np.array([a * (1 + e), math.acos(h[2] / np.linalg.norm(h))])

    step = 1e-3
    partials = np.column_stack([(targets(dv + step * u) - targets(dv - step * u)) / (2 * step) for u in np.eye(3)])
    sv, sa = 0.005, math.radians(0.5)
    b = dp.bell(partials, dv, sv, sa, level=95.0)
    burns = dp.execution_errors(dv, sv, sa, np.random.default_rng(9), 50_000)
    samples = np.array([targets(x) for x in burns])
    mc = samples.std(axis=0)
    # measured: BELL 0.6405 m and 2.401e-5 rad, the samples 0.6420 m and 2.402e-5 rad (-0.23 %, -0.05 %)
    assert np.all(np.abs(b.sigma - mc) < 0.015 * mc)  # sampling error 0.3 % (1-sigma) and the linearization
    assert np.allclose(b.at_level, b.sigma * 1.959964, rtol=1e-6)
