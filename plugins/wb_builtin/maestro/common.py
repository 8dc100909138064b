"""What the MAESTRO modes share: the case's start state and central body's mu, the Result
of a mode that flies no trajectory, vectors for the JSON. The modes' modules import only
what declaring their sections needs; the computations (scipy, the engine, the kernels)
load when a mode runs, so `workbench validate` and the plugin listing stay light."""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.plugin import IM, IR, IV

G0 = 9.80665  # m/s^2


def start(case, registry=None):
    """(r, v, mass, mu) of the case's initial state about its central body (SI), as the
    engine starts a flight (any ``initial_state`` form: Cartesian, elements, ...)."""
    from workbench.engine.flight import FlightModel

    model = FlightModel(case, registry)
    inputs = dict(case.inputs)
    y = model.initial_state(inputs)
    return (np.array(y[IR:IR + 3]), np.array(y[IV:IV + 3]), float(y[IM]),
            float(model.environment(inputs).mu))


def vec(v) -> list[float]:
    return [float(x) for x in v]


def fuel(mass: float, dv: float, isp: float) -> float:
    """kg spent for ``dv`` (m/s) from ``mass`` (kg) at specific impulse ``isp`` (s)."""
    return mass * -math.expm1(-dv / (G0 * isp)) if math.isfinite(dv) else math.inf


def result(case, mode: str, status: str, message: str, t0: float, block: dict, flight=None,
           trajectories: int = 0):
    """The mode's Result (loaded here: the runners load the engine, which listing the
    modes' sections must not)."""
    from workbench.plugin import Result

    return Result(status=status, message=message, case_name=case.name, case_file=case.file, mode=mode,
                  trajectories=trajectories, wall_s=time.perf_counter() - t0, first_flight=flight,
                  final_flight=flight, block=block)
