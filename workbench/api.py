"""The Python API for scripts: load a case, change it, run it, fly it, study it.

```python
import workbench as wb

case = wb.load_case("cases/nbody/example1_jupiter_rendezvous_start.yaml")
faster = case.with_values({"stage[1].isp": "5500 s", "target.theta": "139 deg"})
result = wb.run(faster)
result.payload_ratio.to("1"), result.solution["costate.lambda_v.x"].to("kg s/m")

trajectory = wb.fly(case)            # one trajectory, no iteration
trajectory["r"].to("au")             # any trajectory quantity at every record
trajectory.write_csv("example1.csv", ["r", "v", "gamma", "mass"])

for point in wb.study(case, grid={"stage[1].isp": ["4500 s", "5000 s"],
                                  "target.theta": ["137 deg", "138 deg"]}):
    print(point.parameters, point.payload_ratio.to("1"))   # as each point finishes
```

**Units: one convention.** Every number the API returns that has a unit is a
:class:`Value`: its SI value and the unit the quantity is shown in (the unit of the JSON
contract and of ``workbench quantities``; degrees for angles). Nothing converts silently:
``value.to("deg")`` gives a float in a unit of the same dimension, ``value.si`` the SI
float, ``value.shown`` the number in the display unit (what the JSON holds). ``float()``
works only for plain numbers (unit ``1``). Values going in (``with_values``, ``study``)
are what a case file takes: a number in the quantity's display unit or ``"<number> <unit>"``.
"""

from __future__ import annotations

import csv
import io
import math
import queue
import threading
from concurrent.futures import Executor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping

import numpy as np

from . import quantities as Q
from .errors import CaseError, WorkbenchError
from .units import UnitError, from_si, parse_unit, parse_value, to_si

__all__ = ["Value", "Matched", "Result", "Point", "Trajectory", "Study", "load_case", "run", "fly", "study"]


# --- values with units ---------------------------------------------------------------------
class Value:
    """A number (or an array) with a unit: the SI value and the display unit.

    >>> v = Value(math.radians(30.0), "deg")
    >>> v.to("rad"), v.to("deg"), v.shown
    (0.5235987755982988, 30.000000000000004, 30.000000000000004)
    """

    __slots__ = ("si", "unit")

    def __init__(self, si, unit: str):
        self.si = si if isinstance(si, np.ndarray) else float(si)
        self.unit = unit or "1"

    def to(self, unit: str):
        """The value in ``unit`` (same dimension as :attr:`unit`, else :class:`UnitError`)."""
        f, dim = parse_unit(unit)
        if dim != parse_unit(self.unit)[1]:
            raise UnitError(f"cannot express a value in {self.unit!r} in {unit!r}")
        return self.si / f

    @property
    def shown(self):
        """The value in its display unit (the number the JSON contract holds)."""
        return self.to(self.unit)

    def __float__(self):
        if parse_unit(self.unit)[1] != (0, 0, 0, 0) or isinstance(self.si, np.ndarray):
            raise TypeError(f"a value in {self.unit!r} converts explicitly: .to(unit) or .si")
        return float(self.si)

    def __array__(self, dtype=None, copy=None):
        raise TypeError(f"a value in {self.unit!r} converts explicitly: .to(unit) or .si")

    def __len__(self):
        return len(self.si)

    def __eq__(self, other):
        if not isinstance(other, Value):
            return NotImplemented
        return parse_unit(self.unit)[1] == parse_unit(other.unit)[1] and np.array_equal(self.si, other.si)

    def __hash__(self):
        return hash((self.unit, self.si if not isinstance(self.si, np.ndarray) else self.si.tobytes()))

    def __repr__(self):
        if isinstance(self.si, np.ndarray):
            return f"Value(array of {len(self.si)} in {self.unit})"
        return f"{self.shown:.10g} {self.unit}" if self.unit != "1" else f"{self.shown:.10g}"


def _value(name: str, si) -> Value:
    try:
        unit = Q.get(name).unit
    except KeyError:
        unit = "1"
    return Value(si, unit)


@dataclass(frozen=True)
class Matched:
    """An achieved end value (``achieved`` of the JSON) with its target."""

    value: Value
    target: Value


@dataclass
class Point:
    """One solution of a study, a grid, a sweep or level 2 (``points`` of the JSON)."""

    index: int
    kind: str
    status: str
    converged: bool
    message: str
    parameters: dict[str, Value]
    solution: dict[str, Value]
    achieved: dict[str, Matched]
    criterion: Value | None
    criterion_name: str
    payload_ratio: Value
    delta_v: Value
    final_mass: Value
    grid_index: tuple | None
    start_error: float
    runs: int
    trajectories: int
    raw: Any = field(repr=False, default=None)  # the runner's SweepPoint (its flight, records)

    @classmethod
    def of(cls, p) -> "Point":
        return cls(index=p.index, kind=p.kind, status=p.status, converged=p.converged, message=p.message,
                   parameters={k: _value(k, v) for k, v in p.parameters.items()},
                   solution={k: _value(k, v) for k, v in p.solution.items()},
                   achieved={k: Matched(_value(k, v), _value(k, p.targets.get(k, math.nan)))
                             for k, v in p.achieved.items()},
                   criterion=_value(p.criterion, p.value), criterion_name=p.criterion,
                   payload_ratio=Value(p.payload_ratio, "1"), delta_v=Value(p.delta_v, "m/s"),
                   final_mass=Value(p.final_mass, "kg"),
                   grid_index=tuple(p.grid_index) if p.grid_index is not None else None,
                   start_error=p.start_error, runs=p.runs, trajectories=p.trajectories, raw=p)

    def to_json(self) -> dict:
        """This point as the JSON contract writes it."""
        return self.raw.to_json()


@dataclass
class Result:
    """The result of :func:`run` or :func:`study`: the fields of the JSON results contract
    (``workbench run --json``), values with units as :class:`Value`.

    ``to_json()`` is the contract itself; ``raw`` the runner's result (flights, records)."""

    status: str
    converged: bool
    message: str
    case: dict
    mode: str
    runs: int
    trajectories: int
    iterations: list[dict]
    solution: dict[str, Value]
    achieved: dict[str, Matched]
    payload_ratio: Value | None
    delta_v: Value | None
    final_mass: Value | None
    mass_ratio: Value | None
    stages: list[dict]
    switches: int | None
    events: list[dict]
    timing: dict
    criterion: Value | None = None
    criterion_name: str = ""
    sweep: dict = field(default_factory=dict)
    points: list[Point] = field(default_factory=list)
    start: dict = field(default_factory=dict)
    epochs: dict = field(default_factory=dict)
    origin_shifts: list[dict] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    block: dict = field(default_factory=dict)  # an analysis mode's own results (JSON: under the mode's name)
    exports: list[dict] = field(default_factory=list)  # the files output.export wrote
    plots: dict = field(default_factory=dict)  # what workbench plot draws (SI)
    raw: Any = field(repr=False, default=None)

    @classmethod
    def of(cls, r) -> "Result":
        data = r.to_json()
        h = r.headline()
        units = {"payload_ratio": "1", "delta_v": "m/s", "final_mass": "kg", "mass_ratio": "1"}
        f = r.final_flight
        iterations = [{"run": rec.run, "flag": rec.flag, "switches": rec.switches, "error": rec.error,
                       "time": Value(rec.time, "s"), "trajectories": rec.trajectories,
                       "x": {k: _value(k, v) for k, v in rec.x.items()},
                       "y": {k: _value(k, v) for k, v in rec.y.items()}} for rec in r.records]
        stages = [{"index": s.index, "delta_v": Value(s.delta_v, "m/s"), "mass_ratio": Value(s.mass_ratio, "1"),
                   "t_start": Value(s.t_start, "s"), "t_end": Value(s.t_end, "s")} for s in f.stages] if f else []
        crit = r.criterion or {}
        return cls(status=r.status, converged=r.converged, message=r.message, case=data["case"], mode=r.mode,
                   runs=r.runs, trajectories=r.trajectories, iterations=iterations,
                   solution={k: _value(k, v) for k, v in r.solution.items()},
                   achieved={k: Matched(_value(k, v), _value(k, r.targets.get(k, math.nan)))
                             for k, v in r.achieved.items()},
                   **{k: Value(h[k], u) if k in h else None for k, u in units.items()},
                   stages=stages, switches=f.switches if f else None,
                   events=[{"time": Value(t, "s"), "quantity": q} for t, q in f.events] if f else [],
                   timing=data["timing"],
                   criterion=_value(crit["name"], crit["value"]) if crit else None,
                   criterion_name=crit.get("name", ""), sweep=dict(r.sweep),
                   points=[Point.of(p) for p in r.points], start=dict(r.start),
                   epochs=data.get("epochs", {}), origin_shifts=data.get("origin_shifts", []),
                   notes=data.get("notes", []), block=dict(data.get(r.mode, {})) if r.block else {},
                   exports=list(data.get("exports", [])), plots=data.get("plots", {}), raw=r)

    def to_json(self) -> dict:
        """The JSON results contract (display units, as ``workbench run --json`` writes)."""
        return self.raw.to_json()

    def json_text(self) -> str:
        """The contract as strict JSON text (non-finite values as null, named in ``message``)."""
        return self.raw.json_text()

    def write_json(self, path) -> None:
        """:meth:`json_text` written atomically."""
        self.raw.write_json(path)

    def write_csv(self, path) -> None:
        """The points table (sweeps, grids, studies, level 2)."""
        self.raw.write_csv(path)

    @property
    def trajectory(self) -> "Trajectory | None":
        """The final (converged or best) trajectory."""
        f = self.raw.final_flight
        return Trajectory(f) if f is not None else None


# --- cases -----------------------------------------------------------------------------------
def load_case(path_or_text, registry=None):
    """A case from a file path, or from YAML text (a string with a newline or a ``:``).

    Bad input raises :class:`~workbench.errors.CaseError` with ``file:line: key: message``.
    ``case.with_values({...})`` changes it by quantity name."""
    from .case import load_case as load_file, loads_case

    if isinstance(path_or_text, Path):
        return load_file(path_or_text, registry)
    text = str(path_or_text)
    if "\n" in text or (":" in text and not Path(text).exists()):
        return loads_case(text, None, registry)
    return load_file(text, registry)


def _stopper(stop):
    """``stop``: None, a callable returning True to stop, or a ``threading.Event``."""
    if stop is None:
        return None
    if hasattr(stop, "is_set"):
        return stop.is_set
    return stop


def run(case, observer=None, stop=None, registry=None) -> Result:
    """Run a case in its mode (a trajectory, level 1, level 2, a sweep or a grid).

    ``observer(event)`` receives every one-line record (:class:`~workbench.runners.RunRecord`),
    sweep point and note as they happen; ``stop`` (a callable or a ``threading.Event``) asks
    the run to stop after the current trajectory: what was solved is in the result. Failure
    to converge is a result (``status``), bad input an exception."""
    from .runners import run as run_case

    return Result.of(run_case(case, registry, observer, _stopper(stop)))


# --- one trajectory --------------------------------------------------------------------------
class Trajectory:
    """One flown trajectory: the integrator's records (every accepted step, the located
    events, the stage ends and, with ``interval``, a record every ``interval``), and any
    trajectory quantity by name as a :class:`Value` array over them.

    ``trajectory["mass"].to("kg")``, ``trajectory.time.to("d")``; ``trajectory.at(name,
    times)`` interpolates between records (a cubic spline per stage: for exact values at
    given times fly with ``interval``). End values: ``trajectory.final(name)`` (vehicle
    quantities such as ``payload_ratio`` too)."""

    def __init__(self, flight):
        self.flight = flight

    @property
    def ok(self) -> bool:
        return self.flight.ok

    @property
    def message(self) -> str:
        return self.flight.message

    @property
    def time(self) -> Value:
        """Time of each record since departure."""
        return Value(np.asarray(self.flight.t, dtype=float).copy(), "s")

    @property
    def stage(self) -> np.ndarray:
        """The stage number (1, 2, ...) of each record."""
        return np.asarray(self.flight.stage_of) + 1

    def __len__(self):
        return len(self.flight.t)

    def __getitem__(self, name: str) -> Value:
        if name in ("t", "time"):
            return self.time
        return _value(name, self.flight.series(Q.canonical(name)))

    def final(self, name: str) -> Value:
        """A trajectory or vehicle quantity at the end of the flight."""
        return _value(name, self.flight.value(Q.canonical(name)))

    def at(self, name: str, times) -> Value:
        """``name`` interpolated at ``times`` (SI seconds, or a :class:`Value`), by a cubic
        spline through the records of the piece of flight each time falls in (a stage, cut at
        its located events); NaN outside the flight. At a record it is the record's value."""
        from scipy.interpolate import CubicSpline

        from .kernels.layout import REC_EVENT

        t_all = np.asarray(self.flight.t, dtype=float)
        v_all = self[name].si
        ts = times.si if isinstance(times, Value) else np.asarray(times, dtype=float)
        # pieces: the stages, cut at every located event (an engine switch is a kink in the
        # mass and the thrust), the event's record ending one piece and starting the next
        event = np.asarray(self.flight.kind) == REC_EVENT
        piece = np.asarray(self.flight.stage_of) * (len(t_all) + 1) + np.cumsum(event)
        out = np.full(np.shape(ts), np.nan)
        for k in np.unique(piece):
            sel = piece == k
            nxt = int(np.flatnonzero(sel)[-1]) + 1
            if nxt < len(t_all) and event[nxt]:
                sel = sel.copy()
                sel[nxt] = True  # and ends the previous one
            t, v = t_all[sel], v_all[sel]
            t, keep = np.unique(t[::-1], return_index=True)  # a repeated time (an event): the later record
            v = v[::-1][keep]
            inside = (ts >= t[0]) & (ts <= t[-1])
            if len(t) >= 2 and inside.any():
                out[inside] = CubicSpline(t, v)(ts[inside]) if len(t) >= 4 else np.interp(ts[inside], t, v)
        return _value(name, out)

    def states(self, times, points: int = 3) -> np.ndarray:
        """(n, 6) positions (m) and velocities (m/s) at ``times`` (s) by MAESTRO's Hermite
        interpolation on the records (positions, velocities and accelerations at ``points``
        records about each time, never across an event; :func:`workbench.interpolation.states`)."""
        from .interpolation import states

        return states(self.flight, times.si if isinstance(times, Value) else times, points)

    def table(self, names: Iterable[str] = ("r", "v", "gamma", "theta", "mass")) -> dict[str, Value]:
        """``time`` and each quantity of ``names`` at every record."""
        return {"time": self.time, **{n: self[n] for n in names}}

    def csv_text(self, names: Iterable[str] = ("r", "v", "gamma", "theta", "mass"), units: Mapping | None = None) -> str:
        """The records as CSV: time [d] and each quantity in its display unit (or ``units``)."""
        units = dict(units or {})
        cols = {"time": self.time, **{n: self[n] for n in names}}
        units.setdefault("time", "d")
        heads = [f"{n} [{units.get(n, v.unit)}]" if units.get(n, v.unit) != "1" else n for n, v in cols.items()]
        data = [v.to(units.get(n, v.unit)) for n, v in cols.items()]
        buf = io.StringIO(newline="")
        w = csv.writer(buf)
        w.writerow(["stage"] + heads)
        for i, s in enumerate(self.stage):
            w.writerow([int(s)] + [repr(float(col[i])) for col in data])
        return buf.getvalue()

    def write_csv(self, path, names: Iterable[str] = ("r", "v", "gamma", "theta", "mass"), units=None) -> None:
        """:meth:`csv_text` written atomically."""
        from .outfiles import write_atomic

        write_atomic(path, self.csv_text(names, units))


def fly(case, inputs: Mapping[str, object] | None = None, interval=None, registry=None) -> Trajectory:
    """Fly one trajectory of ``case`` (no iteration), with ``inputs`` changed by quantity name
    (as :meth:`~workbench.case.model.Case.with_values`) and, with ``interval`` (seconds or
    ``"1 d"``), a record every ``interval`` besides the integrator's steps."""
    from .engine.flight import FlightModel
    from .registry import default_registry
    from .runners.faults import fly_guarded

    if inputs:
        case = case.with_values(inputs, registry)
    if interval is not None:
        try:
            dt = parse_value(interval, "s")
        except UnitError as exc:
            raise CaseError(str(exc), file=case.file, key="interval") from None
        if not dt > 0.0:
            raise CaseError(f"expected a value > 0 s, got {interval!r}", file=case.file, key="interval")
        case = replace(case, output=replace(case.output, interval=dt, steps=0))
    model = FlightModel(case, registry or default_registry())
    return Trajectory(fly_guarded(model, dict(case.inputs)))


# --- studies ---------------------------------------------------------------------------------
class Study:
    """A study running in the background: iterate over it for its :class:`Point` objects as
    they finish (in the order they finish), :meth:`result` for the whole :class:`Result`
    (the points in grid or list order); :meth:`cancel` stops it after the points being
    solved."""

    def __init__(self, target):
        self._queue: queue.Queue = queue.Queue()
        self._stop = threading.Event()
        self._result = None
        self._error: BaseException | None = None

        def work():
            try:
                self._result = target(self._observe, self._stop.is_set)
            except BaseException as exc:  # noqa: BLE001 - re-raised in the caller's thread
                self._error = exc
            finally:
                self._queue.put(None)

        self._thread = threading.Thread(target=work, name="workbench-study", daemon=True)
        self._thread.start()

    def _observe(self, event):
        from .runners.result import SweepPoint

        if isinstance(event, SweepPoint):
            self._queue.put(Point.of(event))

    def __iter__(self) -> Iterator[Point]:
        while True:
            item = self._queue.get()
            if item is None:
                self._queue.put(None)  # a second iteration ends at once
                return
            yield item

    def cancel(self) -> None:
        """Stop after the points being solved (those are kept)."""
        self._stop.set()

    def result(self) -> Result:
        """Wait for the study and return its :class:`Result` (``points`` in grid or list order);
        an exception of the study (bad input) is raised here."""
        self._thread.join()
        if self._error is not None:
            raise self._error
        return Result.of(self._result)


def study(case, points: list[Mapping[str, object]] | None = None, grid: Mapping[str, list] | None = None,
          executor=None, registry=None) -> Study:
    """Solve the case's level-1 (or level-2) problem at independent points, each warm-started
    from a solved neighbour, on an executor; the results do not depend on the executor.

    ``grid``: ``{quantity: [values]}``, every combination (as ``sweep.scheme: grid``);
    ``points``: a list of ``{quantity: value}`` (a quantity a point leaves out keeps the
    case's value; each point starts from its neighbour in the minimum spanning tree of the
    points, see :func:`workbench.runners.grid.points_plan`). Neither: the case's own grid.
    Values are as in a case file (``"3100 s"``, or numbers in the quantity's display unit);
    the quantities are the case's inputs or its level-1 targets ``target.<q>``.

    ``executor``: None (the case's ``sweep.executor`` / ``sweep.workers``, else a local
    process pool, one worker per CPU), a number of local processes (1: in this process),
    ``"processes"``, a Dask scheduler address (``"tcp://host:8786"``), or any
    ``concurrent.futures.Executor`` (``ProcessPoolExecutor``, a Dask client's
    ``get_executor()``), which is left open.
    """
    from .case.model import SweepSpec
    from .executors import is_address
    from .registry import default_registry
    from .runners.grid import run_grid

    registry = registry or default_registry()
    if case.level1 is None or not case.level1.vary:
        raise WorkbenchError(f"{case.file or case.name}: a study solves the case's level-1 problem at each point; "
                             "this case has none (level1.vary)")
    if points is not None and grid is not None:
        raise WorkbenchError("study: give points or grid, not both")
    base = case.sweep if case.sweep is not None and case.sweep.scheme == "grid" else None
    si_points = None
    if grid is not None:
        names = [_settable(case, n) for n in grid]
        values = tuple(tuple(_si(case, n, v, f"grid.{n}[{i + 1}]") for i, v in enumerate(_listed(grid[g], g)))
                       for n, g in zip(names, grid))
        spec = SweepSpec("grid", tuple(names), values)
    elif points is not None:
        si_points = []
        for k, pt in enumerate(points, 1):
            si_points.append({_settable(case, n): _si(case, _settable(case, n), v, f"points[{k}].{n}")
                              for n, v in pt.items()})
        if not si_points:
            raise WorkbenchError("study: no points")
        names = list(dict.fromkeys(n for p in si_points for n in p))
        spec = SweepSpec("grid", tuple(names), tuple((p.get(n, math.nan) for n in names) for p in si_points))
    elif base is not None:
        spec = base
    else:
        raise WorkbenchError("study: give points or grid (the case has no grid of its own)")
    if base is not None and spec is not base:  # the case's own step control, criterion, workers
        spec = replace(base, quantities=spec.quantities, values=spec.values)
    workers = None
    if isinstance(executor, int) and not isinstance(executor, bool):
        workers, executor = executor, None
    elif isinstance(executor, str):
        if executor != "processes" and not is_address(executor):
            raise WorkbenchError(f"study: executor {executor!r}: expected processes, a Dask scheduler address "
                                 "(tcp://HOST:PORT), a number of processes or a concurrent.futures.Executor")
        spec, executor = replace(spec, executor=executor), None
    elif executor is not None and not isinstance(executor, Executor):
        raise WorkbenchError(f"study: executor {executor!r} is not a concurrent.futures.Executor")
    if workers is not None:
        spec = replace(spec, workers=workers, executor="processes")
    studied = replace(case, sweep=spec)

    def target(observer, should_stop):
        from .runners.multistart import resolve_costates

        c = studied
        if c.level1.start is not None:  # costates: auto, solved once before the points
            c, start = resolve_costates(c, registry, observer, should_stop)
            if c is None:
                return start
        return run_grid(c, registry, observer, should_stop, executor=executor, points=si_points)

    return Study(target)


def _listed(values, name):
    if not isinstance(values, (list, tuple, np.ndarray)) or len(values) == 0:
        raise WorkbenchError(f"study: grid.{name}: expected a non-empty list of values, got {values!r}")
    return list(values)


def _settable(case, name) -> str:
    """A quantity a study may set: an input of the case or a level-1 target (the loader's rule)."""
    q = None
    try:
        q = Q.get(str(name))
    except KeyError:
        pass
    matched = [m.quantity for m in case.level1.match]
    ok = q is not None and ((q.kind == "input" and q.name in case.inputs) or
                            (q.kind == "target" and q.name[len(Q.TARGET_PREFIX):] in matched))
    if not ok:
        allowed = list(case.inputs) + [Q.TARGET_PREFIX + m for m in matched]
        raise CaseError(f"{name!r} is not an input or a level-1 target of this case (allowed: {', '.join(allowed)})",
                        file=case.file, key=f"study.{name}")
    if q.name in case.level1.vary:
        raise CaseError(f"{q.name!r} is a level-1 variable (level1.vary); a study cannot set it",
                        file=case.file, key=f"study.{name}")
    return q.name


def _si(case, name: str, raw, where: str) -> float:
    if isinstance(raw, Value):
        try:
            return float(raw.to(Q.get(name).unit)) * parse_unit(Q.get(name).unit)[0]
        except UnitError as exc:
            raise CaseError(str(exc), file=case.file, key=f"study.{where}") from None
    try:
        return parse_value(raw, Q.get(name).unit)
    except UnitError as exc:
        raise CaseError(str(exc), file=case.file, key=f"study.{where}") from None


# kept importable for scripts that convert by hand
__all__ += ["to_si", "from_si"]
