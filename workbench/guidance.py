"""Midcourse guidance: MAESTRO's targeting iteration and guidance laws (MDCORS, SENSO, TARGET;
CR-132910 l. 416-437, 4682-4862, 7440-7442; inventory 2.3).

A velocity correction DV at the execution time nulls the constraint errors Psi(DV) = Psi-bar
- Psi (B.T, B.R, the time of flight, v-infinity, ...) by a generalized Newton iteration
with secant partials: each component of DV perturbed by DINK (0.3 m/s), G = dPsi/dDV, the
step from the law, limited to ALIMIT = MCLIM DINK, at most NT trials, partials regenerated
on the first NGROPT trials and reused after (MDCORS steps 3-6).

The laws, with R1, R2, R3 the rows of G for the constraints they use:

* :func:`minimum_fuel` (MFG, two constraints): the least |DV| that nulls the two errors to
  first order, DV = -C (psi1, psi2, 0)^T with C the inverse of [R1; R2; R1 x R2], then
  projected onto the critical plane (normal to C3, the third column): the step has no part
  along the critical direction, in which a correction changes neither constraint;
* :func:`fixed_time_of_arrival` (FTA, three constraints: B.T, B.R and the time of flight),
  and alike FTE (v-infinity third) and VTE (the circular-excess speed third): DV = -G^-1 psi
  (the 3x3 inverse printed as (R2 x R3, R3 x R1, R1 x R2) / ((R1 x R2) . R3), l. 4825-4837).

:func:`target` runs the iteration for any law on any Psi(DV) (a flight to closest approach
in the modes; anything in the tests).
SI: m/s for DV; Psi in its own units (m, s, m/s).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

DINK = 0.3  # m/s, the secant perturbation (input 479: 0.0003 km/s)


def minimum_fuel(G: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """MFG's correction for the first two rows of ``G`` (2x3 or more) and errors ``psi``:
    the minimum-norm DV with G[:2] DV = -psi[:2], built as MDCORS does (adjoin R1 x R2, invert,
    project onto the critical plane)."""
    r1, r2 = np.asarray(G[0], float), np.asarray(G[1], float)
    m = np.array([r1, r2, np.cross(r1, r2)])
    c = np.linalg.inv(m)
    dv = -c @ np.array([psi[0], psi[1], 0.0])
    c3 = c[:, 2]
    return dv - (c3 @ dv) / (c3 @ c3) * c3


def critical_direction(G: np.ndarray) -> np.ndarray:
    """The unit direction in which a correction changes neither of the first two constraints
    (R1 x R2)."""
    d = np.cross(np.asarray(G[0], float), np.asarray(G[1], float))
    return d / np.linalg.norm(d)


def fixed_time_of_arrival(G: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """FTA (and FTE, VTE with their third rows): DV = -G^-1 psi for three constraints, by the
    printed cross-product form of the inverse."""
    r1, r2, r3 = (np.asarray(G[k], float) for k in range(3))
    det = float(np.cross(r1, r2) @ r3)
    if det == 0.0:
        raise np.linalg.LinAlgError("the three constraint gradients are coplanar")
    cols = np.column_stack([np.cross(r2, r3), np.cross(r3, r1), np.cross(r1, r2)]) / det
    return -cols @ np.asarray(psi[:3], float)


LAWS = {"minimum-fuel": minimum_fuel, "fixed-time-of-arrival": fixed_time_of_arrival,
        "fixed-target-energy": fixed_time_of_arrival, "variable-target-energy": fixed_time_of_arrival}


@dataclass
class Targeting:
    """The outcome of :func:`target`."""

    converged: bool
    message: str
    dv: np.ndarray
    psi: np.ndarray  # the errors at dv
    trials: int
    evaluations: int
    G: np.ndarray | None = None  # the last partials
    history: list = field(default_factory=list)  # (trial, DV, psi) per trial


def partials(fun: Callable, dv: np.ndarray, psi: np.ndarray, dink: float = DINK) -> np.ndarray:
    """Secant partials dPsi/dDV: each component of ``dv`` perturbed by ``dink`` (SENSO, IR = 2)."""
    cols = []
    for k in range(3):
        step = np.zeros(3)
        step[k] = dink
        cols.append((np.asarray(fun(dv + step), float) - psi) / dink)
    return np.column_stack(cols)


def target(fun: Callable, dv0, tolerances, law: str = "minimum-fuel", dink: float = DINK,
           limit: float = 100.0 * DINK, trials: int = 20, regenerate: int = 20, G0=None) -> Targeting:
    """Null ``fun(dv)`` (the errors Psi-bar - Psi, a vector whose first entries are the law's
    constraints) within ``tolerances`` (one per constraint the law uses) from ``dv0`` (m/s).

    ``limit`` is ALIMIT (m/s, the largest change of DV per trial); ``regenerate`` NGROPT
    (trials with new partials; later trials reuse the last); ``G0`` partials to start from
    (Monte Carlo samples reuse the anchor's)."""
    if law not in LAWS:
        raise ValueError(f"target: unknown guidance law {law!r}; choose one of {', '.join(LAWS)}")
    step_of = LAWS[law]
    tol = np.asarray(tolerances, float)
    k = len(tol)
    dv = np.asarray(dv0, float).copy()
    psi = np.asarray(fun(dv), float)
    evaluations, G = 1, (None if G0 is None else np.asarray(G0, float))
    history = []
    for trial in range(trials + 1):
        history.append((trial, dv.copy(), psi.copy()))
        if not np.all(np.isfinite(psi)):
            return Targeting(False, f"trial {trial}: the constraints are not finite", dv, psi, trial, evaluations, G,
                             history)
        if np.all(np.abs(psi[:k]) <= tol):
            return Targeting(True, f"converged in {trial} trials", dv, psi, trial, evaluations, G, history)
        if trial == trials:
            break
        if G is None or trial < regenerate:
            G = partials(fun, dv, psi, dink)
            evaluations += 3
        try:
            step = step_of(G, psi)
        except np.linalg.LinAlgError as exc:
            return Targeting(False, f"trial {trial}: singular partials ({exc})", dv, psi, trial, evaluations, G,
                             history)
        if law == "minimum-fuel":  # MFG's correction is the whole DV, re-projected each trial
            new = dv + step
            c3 = critical_direction(G)
            step = new - (c3 @ new) * c3 - dv
        size = float(np.linalg.norm(step))
        if size > limit:
            step *= limit / size
        dv = dv + step
        psi = np.asarray(fun(dv), float)
        evaluations += 1
    worst = float(np.max(np.abs(psi[:k]) / tol))
    return Targeting(False, f"not converged in {trials} trials (worst error {worst:.3g} tolerances)", dv, psi,
                     trials, evaluations, G, history)

