"""Results of runners and the JSON results contract.

Contract (``workbench run CASE --json FILE``), stable keys:

``status``        "converged", "not-converged", "completed" (single trajectory), "failed",
                  "cancelled"
``converged``     bool
``message``       one line; it ends with the names of values written as null because
                  they are not finite (the JSON is strict: no NaN or Infinity)
``case``          name and file
``mode``          "trajectory", "level1", "level2" or "sweep"
``runs``          number of one-line records (as NBODY numbers its runs)
``trajectories``  every integration, finite-difference perturbations included
``iterations``    the one-line records: run, flag (E/N/P), switches, error, time,
                  x (by quantity name), y (by quantity name)
``solution``      independent variables {name: {"value", "unit"}} in display units
``achieved``      dependent variables {name: {"value", "target", "unit"}}
``payload_ratio``, ``delta_v`` (m/s), ``final_mass`` (kg), ``mass_ratio``
``stages``        per stage: index, delta_v, mass_ratio, t_start, t_end
``timing``        wall_s, trajectories, rhs_evaluations, steps

With ``costates: auto`` (``level1.start``):

``start``         method, samples, seed, criterion, solved (starts that ran), converged,
                  won (the index of the start whose solution is the result), costates
                  (every costate input of the result, SI: what a case gives to fly it),
                  optima (the distinct local optima: criterion, final_mass, payload_ratio,
                  switches, starts), starts (per start: index, status, message, method, criterion,
                  final_mass, payload_ratio, switches, tau, runs, trajectories, wall_s, and
                  for the homotopy its steps, last epsilon and smoothed_final_mass)

Level 2 and sweeps add:

``criterion``     {name, value, unit}: Gamma (IBB) of the final solution
``sweep``         scheme, quantities, criterion (sweeps only)
``points``        one entry per solution (:class:`SweepPoint`): index, kind ("point" for a
                  sweep or grid point, "level2" for a level-2 evaluation), status,
                  converged, message, parameters {name: {value, unit}} (the swept values
                  or Z), l_s (eq. (135), multidimensional sweeps), grid_index, start_error
                  (tau of the point's first trajectory), runs, trajectories, solution,
                  achieved, criterion, payload_ratio, delta_v, final_mass, printed (a full
                  output was requested there: SVALUE). ``write_csv`` writes the same table.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass, field
from typing import Any

from .. import quantities as Q
from ..outfiles import finite_json, write_atomic
from .faults import NUMERICAL_FAULTS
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
    trajectories: int = 0  # trajectories flown so far in this run, perturbations included
    shifts: tuple = ()  # sphere-of-influence origin shifts of the trajectory: (t, from, to)

    def to_json(self) -> dict:
        return {"run": self.run, "flag": self.flag, "switches": self.switches, "error": _num(self.error),
                "time": self.time, "trajectories": self.trajectories,
                "origin_shifts": [{"time": t, "from": a, "to": b} for t, a, b in self.shifts],
                "x": {k: _disp(k, v) for k, v in self.x.items()},
                "y": {k: _disp(k, v) for k, v in self.y.items()}}


@dataclass
class SweepNote:
    """A line of text for the one-line summary of a sweep or level 2 (a step cut back, a
    point that failed); observers receive it besides :class:`RunRecord` and :class:`SweepPoint`."""

    text: str


@dataclass
class SweepPoint:
    """One solution of a sweep, a grid or level 2 (values in SI); its YIELDS line is
    :func:`workbench.report.yields_line` (l. 1616, 1822)."""

    index: int
    kind: str  # "point" (sweep or grid) or "level2" (one evaluation of Gamma(Z))
    parameters: dict[str, float]  # swept quantities or Z
    status: str  # converged, not-converged, failed
    message: str = ""
    start_error: float = math.nan  # tau of the point's first trajectory
    runs: int = 0
    trajectories: int = 0
    solution: dict[str, float] = field(default_factory=dict)  # X (and Z)
    achieved: dict[str, float] = field(default_factory=dict)  # Y
    targets: dict[str, float] = field(default_factory=dict)
    criterion: str = "payload_ratio"
    value: float = math.nan  # the criterion
    payload_ratio: float = math.nan
    delta_v: float = math.nan
    final_mass: float = math.nan
    homotopy: float | None = None  # l_s of eq. (135)
    grid_index: tuple | None = None
    printed: bool = False
    flight: Any = None  # the solution's trajectory (full outputs); not in the JSON
    evaluation: Any = None  # the level-1 evaluation of the solution; not in the JSON
    records: list = field(default_factory=list)  # grid points: their one-line records
    rhs_evaluations: int = 0  # grid points: counts of their trajectories
    steps: int = 0
    progress: tuple | None = None  # grid points: (points done, points in all)

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def to_json(self) -> dict:
        return {"index": self.index, "kind": self.kind, "status": self.status, "converged": self.converged,
                "message": self.message, "parameters": {k: _valunit(k, v) for k, v in self.parameters.items()},
                "l_s": self.homotopy, "grid_index": list(self.grid_index) if self.grid_index else None,
                "start_error": _num(self.start_error), "runs": self.runs, "trajectories": self.trajectories,
                "solution": {k: _valunit(k, v) for k, v in self.solution.items()},
                "achieved": {k: dict(_valunit(k, v), target=_disp(k, self.targets.get(k, math.nan)))
                             for k, v in self.achieved.items()},
                "criterion": dict(_valunit(self.criterion, self.value), name=self.criterion),
                "payload_ratio": _num(self.payload_ratio), "delta_v": _num(self.delta_v),
                "final_mass": _num(self.final_mass), "printed": self.printed}

    def csv_row(self) -> dict:
        row = {"index": self.index, "kind": self.kind, "status": self.status, "l_s": self.homotopy,
               "grid_index": " ".join(map(str, self.grid_index)) if self.grid_index else ""}
        row.update({_col(k): _disp(k, v) for k, v in self.parameters.items()})
        row.update({"start_error": _num(self.start_error), "runs": self.runs, "trajectories": self.trajectories,
                    _col(self.criterion): _disp(self.criterion, self.value),
                    "payload_ratio": _num(self.payload_ratio),
                    "delta_v [m/s]": _num(self.delta_v), "final_mass [kg]": _num(self.final_mass)})
        row.update({_col(k): _disp(k, v) for k, v in self.solution.items()})
        row.update({_col(k): _disp(k, v) for k, v in self.achieved.items()})
        return row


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
    points: list[SweepPoint] = field(default_factory=list)  # sweeps, grids, level 2
    sweep: dict = field(default_factory=dict)  # scheme, quantities, criterion
    criterion: dict = field(default_factory=dict)  # {name, value} (SI) of the final solution
    start: dict = field(default_factory=dict)  # costates: auto: the method, the starts, which won, the optima
    # an analysis mode's own block of the JSON (under the mode's name), and the files exporters wrote
    block: dict = field(default_factory=dict)
    exports: list = field(default_factory=list)
    figures: list = field(default_factory=list)  # a mode's own plots (workbench.plots.PlotSpec)

    @property
    def converged(self) -> bool:
        return self.status in ("converged", "completed")

    @property
    def runs(self) -> int:
        return len(self.records)

    def headline(self) -> dict:
        """Payload ratio, delta-v, final mass and mass ratio of the final flight; a figure
        that cannot be formed (the zero masses of a flight that failed at its start) is NaN."""
        f = self.final_flight
        if f is None:
            return {}
        return {"payload_ratio": _figure(lambda: f.payload_ratio), "delta_v": _figure(lambda: f.delta_v),
                "final_mass": _figure(lambda: f.final_mass),
                "mass_ratio": _figure(lambda: f.final_mass / f.initial_mass)}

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
        out.update(self.headline())  # NaN where not finite: json_text writes null and says so
        if f is not None:
            out["stages"] = [{"index": s.index, "delta_v": _num(s.delta_v), "mass_ratio": s.mass_ratio,
                              "t_start": s.t_start, "t_end": s.t_end} for s in f.stages]
            out["switches"] = f.switches
            out["events"] = [{"time": t, "quantity": q} for t, q in f.events]
            out["origin_shifts"] = [{"time": t, "from": a, "to": b} for t, a, b in f.shifts]
            if f.epoch is not None:  # calendar epochs next to flight times
                from .. import epochs

                out["epochs"] = {k: {"tdb_seconds_past_j2000": f.epoch + t, "tdb": epochs.iso(f.epoch + t, "TDB"),
                                     "utc": epochs.iso(f.epoch + t, "UTC"), "flight_time": t}
                                 for k, t in (("departure", 0.0), ("arrival", f.final_t))}
                for item in out["origin_shifts"]:
                    item["tdb"] = epochs.iso(f.epoch + item["time"], "TDB")
        if self.criterion:
            name = self.criterion["name"]
            out["criterion"] = dict(_valunit(name, self.criterion["value"]), name=name)
        if self.sweep:
            out["sweep"] = dict(self.sweep)
            from ..report import homotopy_note

            note = homotopy_note(self)
            if note:
                out["notes"] = [note]
        if self.start:
            out["start"] = dict(self.start)
        if self.block:
            out[self.mode] = dict(self.block)
        if self.exports:
            out["exports"] = list(self.exports)
        if self.points or self.mode in ("sweep", "level2"):
            out["points"] = [p.to_json() for p in self.points]
        if self.final_flight is not None or self.points or self.figures:  # the figures' data, for ``workbench plot``
            from ..plots import to_json as plots_json

            out["plots"] = plots_json(None, self)
        out["timing"] = {"wall_s": self.wall_s, "trajectories": self.trajectories,
                         "rhs_evaluations": self.rhs_evaluations, "steps": self.steps}
        return out

    def csv_text(self) -> str:
        """The points table (sweeps, grids, level 2) as CSV, values in display units."""
        rows = [p.csv_row() for p in self.points]
        columns: list[str] = []
        for row in rows:
            columns.extend(k for k in row if k not in columns)
        buf = io.StringIO(newline="")
        w = csv.DictWriter(buf, fieldnames=columns or ["index"])
        w.writeheader()
        w.writerows(rows)
        return buf.getvalue()

    def json_text(self) -> str:
        """The results contract as JSON text: strict JSON, so a value that is not finite
        (the payload ratio of a failed flight, a NaN that escaped a kernel) is ``null``,
        and the message says which values those are."""
        data, nulls = finite_json(self.to_json())
        if nulls:
            shown = ", ".join(nulls[:6]) + (f" and {len(nulls) - 6} more" if len(nulls) > 6 else "")
            data["message"] = f"{data['message']}; not finite, written as null: {shown}"
        return json.dumps(data, indent=2, allow_nan=False) + "\n"

    def write_csv(self, path) -> None:
        """:meth:`csv_text` written atomically (:func:`workbench.outfiles.write_atomic`)."""
        write_atomic(path, self.csv_text())

    def write_json(self, path) -> None:
        """:meth:`json_text` written atomically (:func:`workbench.outfiles.write_atomic`)."""
        write_atomic(path, self.json_text())


def _figure(fn) -> float:
    try:
        return float(fn())
    except NUMERICAL_FAULTS:
        return math.nan


def _num(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def _disp(name, v):
    try:
        return _num(from_si(v, Q.get(name).unit))
    except KeyError:
        return _num(v)


def _valunit(name, v):
    return {"value": _disp(name, v), "unit": Q.get(name).unit}


def _col(name):
    unit = Q.get(name).unit
    return f"{name} [{unit}]" if unit and unit != "1" else name
