"""Faults that end as results: a numerical fault fails one trajectory, a raising plugin
ends the run as ``failed``, and in both cases everything solved so far is kept.

* :data:`NUMERICAL_FAULTS` are the exceptions of arithmetic gone wrong: division by zero
  (in plain Python; the compiled kernels use IEEE arithmetic and report a non-finite
  state as a failed step), overflow (``math.exp``), math
  domain errors (``ValueError``) and LAPACK failures (``numpy.linalg.LinAlgError`` is a
  ``ValueError``). A trajectory that meets one is a failed trajectory, as one whose state
  turns non-finite in the kernel: the solver sees tau = inf and steps back.
* A flight whose record buffer filled up is failed too: its last record is not its end.
* :class:`PluginFault` carries any other exception of a plugin (a solver, an optimizer, an
  integrator) up to the runner, named by the plugin; the runner ends the run as
  ``failed`` with the best trajectory and every point solved.
"""

from __future__ import annotations

from ..engine.flight import Flight, _failed
from ..errors import WorkbenchError
from ..kernels.layout import C_OVERFLOW

NUMERICAL_FAULTS = (ArithmeticError, ValueError)


class PluginFault(Exception):
    """A plugin raised something other than a numerical fault; the message names it."""


class RunControl(Exception):
    """Base of the runner's own control flow through plugins (MAXNUM reached, a stop
    request, a faltering or stalled iteration): never a plugin's fault."""


def fault_text(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__


def fly_guarded(model, inputs, sens=()) -> Flight:
    """``model.fly(inputs, sens)``; a numerical fault gives a failed flight with its reason,
    any other exception (bad input found in flight aside) a :class:`PluginFault` naming
    the integrator plugin."""
    try:
        flight = model.fly(inputs, sens)
    except NUMERICAL_FAULTS as exc:
        return _failed(f"numerical fault in the flight ({fault_text(exc)})")
    except (WorkbenchError, RunControl):
        raise
    except Exception as exc:  # noqa: BLE001 - a plugin's bug must end as a result, not a traceback
        name = model.case.integrator.name
        raise PluginFault(f"the flight raised {fault_text(exc)} (integrator plugin {name!r})") from exc
    records = model.records
    if flight.ok and records.counters[C_OVERFLOW]:
        # the integrator stops recording when the buffer is full but flies on: the flight's
        # end values (the last record) would be those of an earlier point
        flight.ok = False
        flight.message = (f"more than {len(records.t)} recorded points: the end of the flight is not "
                          "recorded (print less often: output.interval, output.steps)")
    return flight


def guarded_plugin_call(kind: str, name: str, fn, *args):
    """Call a solver's or optimizer's entry point. Numerical faults propagate (the caller
    makes them a failed result), as do the runner's control flow and bad input; any other
    exception becomes a :class:`PluginFault` naming the plugin."""
    try:
        return fn(*args)
    except (PluginFault, RunControl, WorkbenchError) + NUMERICAL_FAULTS:
        raise
    except Exception as exc:  # noqa: BLE001 - reported by the plugin's name
        raise PluginFault(f"{kind} plugin {name!r} raised {fault_text(exc)}") from exc
