"""The contract between the engine and integrator plugins.

An integrator advances a :class:`Segment` (one stage, or the part of it up to a user
event) in place and returns a status code from :mod:`workbench.kernels.rk4_nbody`
(DONE, EVENT, MAX_STEPS, FAILED). Accepted points are written to the
:class:`RecordBuffer`; the counters carry steps, cutbacks, right-hand-side evaluations
and engine switches across segments of one flight.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..kernels import rk4_nbody as K
from ..kernels.layout import NY


class RecordBuffer:
    """Preallocated arrays for the accepted points of a flight (reused between flights)."""

    def __init__(self, capacity: int = 20000):
        self.t = np.empty(capacity)
        self.y = np.empty((capacity, NY))
        self.info = np.empty((capacity, 6))  # eps, kind, theta, step number, cutbacks, step size
        self.counters = np.zeros(K.N_COUNTERS, dtype=np.int64)
        self.floats = np.zeros(K.N_FLOATS)

    def reset(self):
        self.counters[:] = 0
        self.floats[:] = 0.0


@dataclass
class EventArrays:
    codes: np.ndarray  # int64 quantity codes
    targets: np.ndarray  # SI
    arm_codes: np.ndarray  # int64, -1: always armed
    arm_values: np.ndarray
    active: np.ndarray  # int64, 1 while searching

    @classmethod
    def empty(cls):
        z = np.zeros(0, dtype=np.int64)
        return cls(z, np.zeros(0), z.copy(), np.zeros(0), z.copy())


@dataclass
class Segment:
    y: np.ndarray  # state block and sensitivity columns (modified in place)
    t: float
    t_end: float
    p: np.ndarray
    eps: float
    k: int  # sensitivity columns
    events: EventArrays
    records: RecordBuffer
    print_dt: float = 0.0
    t_print: float = 0.0
    max_steps: int = 100000

    @property
    def h(self) -> float:
        return float(self.records.floats[K.F_H])

    @h.setter
    def h(self, value: float):
        self.records.floats[K.F_H] = value

    @property
    def theta(self) -> float:
        return float(self.records.floats[K.F_THETA])
