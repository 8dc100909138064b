"""Dispersions for Monte Carlo and linear error analysis: MAESTRO's COVERT, BIGMAT, MONTE's
sampling and execution errors, PRX and BELL (CR-132910 l. 2193-2364, 2908-2953, 4602-4606,
4987-5120; inventory 2.4, 5.9).

* :func:`covariance_from_terms` builds the 6x6 injection covariance from MAESTRO's 21
  upper-triangle terms (COV, inputs 56-76, row by row: xx, xy, ..., x-zdot, yy, ...);
  :func:`local_tangent_frame` and :func:`inertial_covariance` turn one given in the local
  tangent plane (x along R, y along (R x V) x R, z along R x V; KCOV = 1) into the inertial
  frame, Q = T C T^T with T = diag(M, M) (COVERT).
* :func:`sample_states` draws x = x-bar + S sqrt(D) n, n ~ N(0, I), with C = S D S^T its
  eigen-decomposition (BIGMAT). MONTE prints y_i = d_i n(0, 1) with d_i "the diagonal
  element of D"; a standard deviation is its square root (inventory 2.4), as used here. The
  generator is numpy's seeded PCG64, not the IBM 360 congruential RANDM1 (its results
  cannot be reproduced bit for bit without the 360's overflow semantics, inventory 5.9).
* :func:`execution_errors` perturbs a burn as MONTE does (l. 5095-5120): the magnitude by
  v sigma_v n(0, 1) plus a resolution error uniform over ``resolution`` (0.1 m/s; none for
  the retro motor), the direction by normal errors v sigma_a n along E = k x V / |k x V| and
  N = V x E.
* :func:`prx` is the two-sided normal quantile of a probability level (PRX: erf(x / sqrt 2)
  = P, l. 4602-4606); :func:`bell` the linear propagation of the execution errors of a burn
  into target quantities (BELL: C_B = P diag(sigma_v^2, sigma_e^2, sigma_n^2) P^T with
  P = (dB / dDV) [V E N], sigma_v^2 = sigma_res^2 + sigma_prop^2 |DV|^2);
  :func:`second_midcourse` BELL's second-midcourse expectation, eqs. (12)-(14):
  DV2 = M d(DV1), E[DV2 DV2^T] = M C1 M^T, the expected DV2 the square root of its trace.
* :func:`executed_burn` applies one draw of MONTE's random numbers to a burn, so that a
  Monte Carlo study can draw every number before it runs its samples.

SI throughout (m, m/s, rad); covariances in the matching squared units.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

#: MONTE's resolution of a burn's magnitude, m/s (0.0001 km/s, l. 5109)
RESOLUTION = 0.1


def covariance_from_terms(terms) -> np.ndarray:
    """The symmetric 6x6 matrix of the 21 upper-triangle ``terms`` taken row by row."""
    terms = np.asarray(terms, dtype=float)
    if terms.shape != (21,):
        raise ValueError(f"covariance_from_terms: 21 upper-triangle terms are needed, got {terms.size}")
    c = np.zeros((6, 6))
    c[np.triu_indices(6)] = terms
    return c + np.triu(c, 1).T


def local_tangent_frame(r, v) -> np.ndarray:
    """The rotation M whose columns are the local tangent plane's axes in the inertial frame:
    R-hat, the in-plane normal to it along the motion ((R x V) x R), and R x V (COVERT)."""
    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    x = r / np.linalg.norm(r)
    h = np.cross(r, v)
    z = h / np.linalg.norm(h)
    return np.column_stack([x, np.cross(z, x), z])


def inertial_covariance(cov_ltp, r, v) -> np.ndarray:
    """A 6x6 covariance given in the local tangent plane, in the inertial frame (position and
    velocity rotated alike)."""
    m = local_tangent_frame(r, v)
    t = np.zeros((6, 6))
    t[:3, :3] = t[3:, 3:] = m
    return t @ np.asarray(cov_ltp, dtype=float) @ t.T


def sample_states(mean, cov, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` states drawn from N(mean, cov) through its eigen-decomposition (BIGMAT): rows of an
    (n, dim) array. ValueError for a covariance that is not symmetric positive semi-definite."""
    cov = np.asarray(cov, dtype=float)
    if not np.allclose(cov, cov.T, rtol=1e-12, atol=0.0):
        raise ValueError("sample_states: the covariance is not symmetric")
    d, s = np.linalg.eigh(cov)
    if d.min() < -1e-12 * max(d.max(), 0.0):
        raise ValueError(f"sample_states: the covariance is not positive semi-definite (eigenvalue {d.min():.3g})")
    sd = np.sqrt(np.clip(d, 0.0, None))
    return np.asarray(mean, dtype=float) + (rng.standard_normal((n, len(d))) * sd) @ s.T


def burn_axes(dv, pole=(0.0, 0.0, 1.0)) -> np.ndarray:
    """Columns V-hat, E = k x V / |k x V| and N = V x E of a burn ``dv`` (MONTE, BELL)."""
    dv = np.asarray(dv, dtype=float)
    vh = dv / np.linalg.norm(dv)
    e = np.cross(np.asarray(pole, dtype=float), vh)
    en = np.linalg.norm(e)
    if en < 1e-12:
        raise ValueError("burn_axes: the burn is along the pole, so E = k x V is not defined")
    e /= en
    return np.column_stack([vh, e, np.cross(vh, e)])


def executed_burn(dv, sigma_magnitude: float, sigma_pointing: float, normals, uniform: float = 0.0,
                  resolution: float = RESOLUTION) -> np.ndarray:
    """The burn executed for the commanded ``dv`` (m/s) given one draw of MONTE's random
    numbers (l. 5095-5120): ``normals`` = (n0, n1, n2) standard normal, ``uniform`` in
    (-1/2, 1/2). Magnitude v (1 + sigma_magnitude n0) + resolution u; direction
    (v V + e E + n N) / sqrt(v^2 + e^2 + n^2) with e = v sigma_pointing n1, n = v sigma_pointing n2.
    The draws are made apart from the burn so that a Monte Carlo run can draw them all
    first (reproducible whatever executes the samples). A zero burn stays zero."""
    dv = np.asarray(dv, dtype=float)
    v = float(np.linalg.norm(dv))
    if v == 0.0:
        return np.zeros(3)
    z = np.asarray(normals, dtype=float)
    return execution_errors_of(dv, sigma_magnitude, sigma_pointing, z[None, :], np.array([float(uniform)]),
                               resolution)[0]


def execution_errors_of(dv, sigma_magnitude: float, sigma_pointing: float, z, u,
                        resolution: float = RESOLUTION) -> np.ndarray:
    """Executed burns (rows) for the commanded ``dv`` and the draws ``z`` (n, 3) standard
    normal and ``u`` (n,) uniform in (-1/2, 1/2) (see :func:`executed_burn`)."""
    axes = burn_axes(dv)
    v = float(np.linalg.norm(dv))
    mag = v + v * sigma_magnitude * z[:, 0] + resolution * u
    e, nn = v * sigma_pointing * z[:, 1], v * sigma_pointing * z[:, 2]
    direction = (v * axes[:, 0][None, :] + e[:, None] * axes[:, 1] + nn[:, None] * axes[:, 2])
    direction /= np.sqrt(v * v + e * e + nn * nn)[:, None]
    return mag[:, None] * direction


def execution_errors(dv, sigma_magnitude: float, sigma_pointing: float, rng: np.random.Generator, n: int = 1,
                     resolution: float = RESOLUTION) -> np.ndarray:
    """``n`` executed burns (rows) for the commanded ``dv`` (m/s): magnitude
    v (1 + sigma_magnitude n0) + resolution u, u ~ U(-1/2, 1/2); direction turned by the
    pointing errors v sigma_pointing n1 along E and n2 along N (``sigma_pointing`` in rad)."""
    z = rng.standard_normal((n, 3))
    u = rng.uniform(-0.5, 0.5, n) if resolution else np.zeros(n)
    return execution_errors_of(dv, sigma_magnitude, sigma_pointing, z, u, resolution)


def prx(percent: float) -> float:
    """The half-width, in standard deviations, of the two-sided normal interval holding
    ``percent`` % (PRX: erf(x / sqrt 2) = percent / 100)."""
    from scipy.special import erfinv  # loaded here: a case's check of its covariance needs no scipy

    if not 0.0 < percent < 100.0:
        raise ValueError(f"prx: the probability level must lie strictly between 0 and 100 % (got {percent})")
    return float(math.sqrt(2.0) * erfinv(percent / 100.0))


class Bell(NamedTuple):
    covariance: np.ndarray  # of the target quantities
    sigma: np.ndarray  # their standard deviations
    at_level: np.ndarray  # sigma times PRX(level)
    burn_covariance: np.ndarray  # of the executed burn, inertial, (m/s)^2


def bell(partials, dv, sigma_magnitude: float, sigma_pointing: float, level: float = 99.0,
         resolution: float = RESOLUTION) -> Bell:
    """The dispersion of the target quantities B (rows of ``partials`` = dB/dDV) caused by the
    execution errors of the burn ``dv`` (BELL): the resolution's uniform error has variance
    resolution^2 / 12."""
    axes = burn_axes(dv)
    v = float(np.linalg.norm(dv))
    var = np.array([(resolution**2) / 12.0 + (sigma_magnitude * v) ** 2, (sigma_pointing * v) ** 2,
                    (sigma_pointing * v) ** 2])
    burn_cov = axes @ np.diag(var) @ axes.T
    p = np.asarray(partials, dtype=float)
    cov = p @ burn_cov @ p.T
    sigma = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    return Bell(cov, sigma, sigma * prx(level), burn_cov)


class SecondMidcourse(NamedTuple):
    map: np.ndarray  # M: the second correction per error of the first, DV2 = M d(DV1)
    covariance: np.ndarray  # E[DV2 DV2^T], (m/s)^2
    expected: float  # sqrt(trace E[DV2 DV2^T]), m/s
    at_level: float  # expected times PRX(level), m/s (BELL's printed EXV2)


def second_midcourse_map(partials_1, partials_2, law: str) -> np.ndarray:
    """BELL's M of eq. (13): the second correction DV2 = -(dB/dDV2)^-1 (dB/dDV1) d(DV1) that
    nulls, by the guidance law ``law``, the constraint errors a first-correction error
    d(DV1) leaves. ``partials_k`` are the law's constraint partials (rows) at the two
    times (the sign convention cancels). For the minimum-fuel law (two rows) dB/dDV2 is
    made square by adjoining the row R1 x R2 and the third column of its inverse is zeroed
    (l. 2303-2310): the minimum-norm DV2, as :func:`workbench.guidance.minimum_fuel` has it."""
    from .guidance import LAWS

    g1 = np.asarray(partials_1, dtype=float)
    g2 = np.asarray(partials_2, dtype=float)
    if law not in LAWS:
        raise ValueError(f"second_midcourse_map: no linear map for the law {law!r} (choose one of {', '.join(LAWS)})")
    rows = 2 if law == "minimum-fuel" else 3
    step = LAWS[law]  # DV = -G2^-1 psi; a first-correction error d(DV1) makes psi = G1 d(DV1)
    return np.column_stack([step(g2, np.r_[g1[:rows, j], np.zeros(3 - rows)]) for j in range(3)])


def second_midcourse(partials_1, partials_2, law: str, burn_covariance, level: float = 99.0) -> SecondMidcourse:
    """BELL's second-midcourse expectation (eq. (14) as it must read, inventory: M times the
    covariance of d(DV1) times M^T): E[DV2 DV2^T] = M C1 M^T with C1 the covariance of the
    executed first burn (:func:`bell`'s ``burn_covariance``); the expected magnitude is the
    square root of its trace, scaled by PRX(``level``) for the printout."""
    m = second_midcourse_map(partials_1, partials_2, law)
    cov = m @ np.asarray(burn_covariance, dtype=float) @ m.T
    expected = float(math.sqrt(max(float(np.trace(cov)), 0.0)))
    return SecondMidcourse(m, cov, expected, expected * prx(level))
