"""Canonical units of a departure: length |R_0|, the circular speed sqrt(mu/|R_0|), the
initial mass and exhaust speed; and the size of the adjoint vector in them.

In these units the costates of a fuel-optimal problem are comparable (the Hamiltonian's
terms Lambda_r.V, Lambda.a and lambda_m mdot are of one size): Lambda ~ M/V,
Lambda_r ~ M/L, lambda_m ~ 1. The level-1 solvers scale their variables by them
(:mod:`workbench.runners.scaling`) and ``costates: auto`` draws and normalizes its starts in
them (:mod:`workbench.runners.starts`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import quantities as Q
from ..kernels.layout import IC, ILM, ILR, ILV, IM, IR, IV


@dataclass(frozen=True)
class CanonicalUnits:
    """L, V = sqrt(mu/L), M and c of a departure; the time unit is L/V."""

    length: float  # m
    speed: float  # m/s
    mass: float  # kg
    exhaust: float  # m/s, the first stage's c = I g (0 without thrust)

    @property
    def time(self) -> float:
        return self.length / self.speed

    @classmethod
    def at(cls, y0, mu: float) -> "CanonicalUnits":
        """The units of a departure state ``y0`` (the state block) about a body of ``mu``."""
        length = float(np.linalg.norm(y0[IR:IR + 3]))
        speed = math.sqrt(mu / length) if mu > 0.0 else max(float(np.linalg.norm(y0[IV:IV + 3])), 1.0)
        return cls(length, speed, float(y0[IM]) or 1.0, float(y0[IC]))

    @classmethod
    def of(cls, model, inputs) -> "CanonicalUnits":
        """The units of a case's departure (its initial state with these inputs)."""
        return cls.at(model.initial_state(inputs), model.environment(model._complete(inputs)).mu)

    def costate_unit(self, name: str) -> float:
        """The canonical unit of a costate input (SI per canonical unit)."""
        if name.startswith("costate.lambda_v."):
            return self.mass / self.speed
        if name.startswith("costate.lambda_r."):
            return self.mass / self.length
        if name == "costate.lambda_m":
            return 1.0
        if name == "lambda0":
            return self.mass / self.speed
        if name in ("psi0",):
            return 1.0
        if name == "psi_dot0":
            return 1.0 / self.time
        kappa = self.exhaust / self.speed if self.exhaust > 0.0 else 1.0  # c lambda / m at lambda = M/V
        if name == "kappa0":
            return kappa
        if name == "kappa_dot0":
            return kappa / self.time
        raise KeyError(name)

    def unit_of(self, name: str) -> float | None:
        """The canonical unit of a physical input by its SI unit (None if it has none)."""
        si = Q.get(name).si_unit
        return {"m": self.length, "m/s": self.speed, "s": self.time, "kg": self.mass}.get(si)


def costate_norm(units: CanonicalUnits, y0, multiplier: float = 0.0) -> float:
    """|(nu0, Lambda V/M, Lambda_r L/M, lambda_m)| of a state block and a cost multiplier:
    the adjoint vector's size in canonical units (the normalization of ``costates: auto``,
    :mod:`workbench.runners.starts`; nu0 is the smoothed problems' cost multiplier)."""
    lv = np.asarray(y0[ILV:ILV + 3]) / (units.mass / units.speed)
    lr = np.asarray(y0[ILR:ILR + 3]) / (units.mass / units.length)
    return float(math.sqrt(np.sum(lv * lv) + np.sum(lr * lr) + float(y0[ILM]) ** 2 + multiplier ** 2))
