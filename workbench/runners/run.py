"""The one entry point front ends call: run a case in its mode."""

from __future__ import annotations

import time

from ..case.model import Case
from ..engine.flight import FlightModel
from ..errors import WorkbenchError
from .faults import PluginFault, fault_text, fly_guarded
from ..registry import Registry, default_registry
from .result import Result


def run_trajectory(case: Case, registry: Registry, observer=None, should_stop=None) -> Result:
    """A single trajectory (NBODY with an empty IA list, l. 653)."""
    t0 = time.perf_counter()
    model = FlightModel(case, registry)
    flight = fly_guarded(model, dict(case.inputs))
    return Result(status="completed" if flight.ok else "failed", message=flight.message,
                  case_name=case.name, case_file=case.file, mode="trajectory", trajectories=1,
                  rhs_evaluations=flight.rhs_evaluations, steps=flight.steps,
                  wall_s=time.perf_counter() - t0, first_flight=flight, final_flight=flight)


def run(case: Case, registry: Registry | None = None, observer=None, should_stop=None) -> Result:
    """Run a case: level 1 if it has a boundary-value problem, else one trajectory.

    Never raises but for bad input (:class:`~workbench.errors.WorkbenchError`) and
    KeyboardInterrupt: the runners turn faults into results that keep what they solved;
    what still escapes them (a mode plugin's own exception, a fault while the problem is
    set up) is a ``failed`` result naming it."""
    t0 = time.perf_counter()
    registry = registry or default_registry()
    try:
        start = None
        if case.mode != "level1" and case.level1 is not None and case.level1.start is not None:
            from .multistart import resolve_costates  # costates: auto, before level 2 or a sweep

            case, start = resolve_costates(case, registry, observer, should_stop)
            if case is None:
                return start
        mode = registry.get("modes", case.mode)()
        result = mode.run(case, registry, observer, should_stop)
        if start is not None:
            result.start = start.start
        write_exports(case, result, registry)
        return result
    except WorkbenchError:
        raise
    except Exception as exc:  # noqa: BLE001 - a result with the reason, not a traceback
        reason = str(exc) if isinstance(exc, PluginFault) else f"mode plugin {case.mode!r} raised {fault_text(exc)}"
        return Result(status="failed", message=reason, case_name=case.name, case_file=case.file,
                      mode=case.mode, wall_s=time.perf_counter() - t0)


def write_exports(case: Case, result: Result, registry: Registry) -> None:
    """Write the files of ``output.export`` (each by its exporter plugin). A failed export
    is named in the result's message; the result itself is kept as it is."""
    from pathlib import Path

    base = Path(case.file).parent if case.file else Path.cwd()
    for spec in case.exports:
        path = base / spec.file
        try:
            exporter = registry.get("exporters", spec.use.name)(**spec.use.options)
            exporter.export(result, case, path)
        except Exception as exc:  # noqa: BLE001 - the run's results stand; the message says what failed
            result.message = (result.message + "; " if result.message else "") + \
                f"export {spec.use.name} to {path} failed: {fault_text(exc)}"
            continue
        result.exports.append({"exporter": spec.use.name, "file": str(path)})
