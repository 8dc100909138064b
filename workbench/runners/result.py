"""Results of runners and the JSON results contract.

Contract (``workbench run CASE --json FILE``), stable keys:

``status``        "converged", "not-converged", "completed" (single trajectory), "failed",
                  "cancelled"
``converged``     bool
``message``       one line
``case``          name and file
``mode``          "trajectory" or "level1"
``runs``          number of one-line records (as NBODY numbers its runs)
``trajectories``  every integration, finite-difference perturbations included
``iterations``    the one-line records: run, flag (E/N/P), switches, error, time,
                  x (by quantity name), y (by quantity name)
``solution``      independent variables {name: {"value", "unit"}} in display units
``achieved``      dependent variables {name: {"value", "target", "unit"}}
``payload_ratio``, ``delta_v`` (m/s), ``final_mass`` (kg), ``mass_ratio``
``stages``        per stage: index, delta_v, mass_ratio, t_start, t_end
``timing``        wall_s, trajectories, rhs_evaluations, steps
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

from .. import quantities as Q
from ..units import from_si


@dataclass
class RunRecord:
    """One line of NBODY's one-line summary (l. 1610-1620), values in SI."""

    run: int
    flag: str  # "E", "N", "P" or ""
    switches: int
    error: float  # tau, eq. (93)
    time: float  # flight time, s
    x: dict[str, float]
    y: dict[str, float]

    def to_json(self) -> dict:
        return {"run": self.run, "flag": self.flag, "switches": self.switches, "error": _num(self.error),
                "time": self.time, "x": {k: _disp(k, v) for k, v in self.x.items()},
                "y": {k: _disp(k, v) for k, v in self.y.items()}}


@dataclass
class Result:
    status: str
    message: str
    case_name: str
    case_file: str | None
    mode: str
    records: list[RunRecord] = field(default_factory=list)
    trajectories: int = 0
    rhs_evaluations: int = 0
    steps: int = 0
    wall_s: float = 0.0
    first_flight: Any = None
    final_flight: Any = None
    solution: dict[str, float] = field(default_factory=dict)  # SI
    achieved: dict[str, float] = field(default_factory=dict)  # SI
    targets: dict[str, float] = field(default_factory=dict)  # SI
    setup: dict = field(default_factory=dict)  # level-1 set-up table

    @property
    def converged(self) -> bool:
        return self.status in ("converged", "completed")

    @property
    def runs(self) -> int:
        return len(self.records)

    def headline(self) -> dict:
        f = self.final_flight
        if f is None:
            return {}
        return {"payload_ratio": f.payload_ratio, "delta_v": f.delta_v, "final_mass": f.final_mass,
                "mass_ratio": f.final_mass / f.initial_mass}

    def to_json(self) -> dict:
        f = self.final_flight
        out = {
            "status": self.status,
            "converged": self.converged,
            "message": self.message,
            "case": {"name": self.case_name, "file": self.case_file},
            "mode": self.mode,
            "runs": self.runs,
            "trajectories": self.trajectories,
            "iterations": [r.to_json() for r in self.records],
            "solution": {k: _valunit(k, v) for k, v in self.solution.items()},
            "achieved": {k: dict(_valunit(k, v), target=_disp(k, self.targets.get(k, math.nan)))
                         for k, v in self.achieved.items()},
        }
        out.update({k: _num(v) for k, v in self.headline().items()})
        if f is not None:
            out["stages"] = [{"index": s.index, "delta_v": _num(s.delta_v), "mass_ratio": s.mass_ratio,
                              "t_start": s.t_start, "t_end": s.t_end} for s in f.stages]
            out["switches"] = f.switches
            out["events"] = [{"time": t, "quantity": q} for t, q in f.events]
        out["timing"] = {"wall_s": self.wall_s, "trajectories": self.trajectories,
                         "rhs_evaluations": self.rhs_evaluations, "steps": self.steps}
        return out

    def write_json(self, path) -> None:
        from pathlib import Path

        Path(path).parent.mkdir(parents=True, exist_ok=True)
        with open(path, "w") as fh:
            json.dump(self.to_json(), fh, indent=2)
            fh.write("\n")


def _num(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def _disp(name, v):
    try:
        return _num(from_si(v, Q.get(name).unit))
    except KeyError:
        return _num(v)


def _valunit(name, v):
    return {"value": _disp(name, v), "unit": Q.get(name).unit}
