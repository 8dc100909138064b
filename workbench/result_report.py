"""The report of a run, one for both front ends: the title, which trajectories are printed,
their full-output blocks, and the closing summary (status, counts, solution, criterion,
points, headline figures). ``workbench run`` prints these lines and the TUI shows them
(Output and Results), so the two cannot diverge.

Plain text (the line formats are :mod:`workbench.report`'s): a front end that renders
Rich markup escapes it (:func:`rich.markup.escape`) or turns markup off.
"""

from __future__ import annotations

from . import report


def title(case) -> str:
    """``NAME  [mode]  FILE``: the first line of a run."""
    return f"{case.name}  [{case.mode}]  {case.file}"


def printed_flights(result) -> list[tuple[str, object]]:
    """(title, flight) of the trajectories a run prints in full, in order: the first, each
    printed solution of a sweep, grid or level 2 (``printed`` points), and the converged
    (or best) one when it is not the first."""
    out = [("FIRST TRAJECTORY", result.first_flight)] if result.first_flight is not None else []
    final = result.final_flight
    for p in getattr(result, "points", ()) or ():
        if p.printed and p.flight is not None and p.flight is not final and p.flight is not result.first_flight:
            out.append((f"SOLUTION AT {report.parameters_text(p.parameters)}", p.flight))
    if final is not None and final is not result.first_flight:
        out.append(("CONVERGED TRAJECTORY" if result.converged else "BEST TRAJECTORY", final))
    return out


def output_lines(case, result) -> list[str]:
    """The full output: each printed trajectory's title and blocks, a blank line between
    blocks (as NBODY's listing has them), then the iteration set-up table."""
    lines: list[str] = []
    for heading, flight in printed_flights(result):
        lines += ["", heading, ""] + report.full_output(flight, case.output_steps, case.central_body)
    if result.setup:
        lines += [""] + report.setup_lines(result.setup)
    return lines


def summary_lines(result, solution: bool = True, points: bool = True) -> list[str]:
    """The closing summary: status, epochs, counts, (the solution), the criterion, (the
    points table) and the headline figures; the n-body note of an XMASS homotopy."""
    lines = [f"status: {result.status}  ({result.message})"]
    lines += report.epoch_lines(result.final_flight)
    lines.append(f"runs: {result.runs}  trajectories: {result.trajectories}  "
                 f"wall: {result.wall_s:.3f} s  rhs evaluations: {result.rhs_evaluations}")
    if solution:
        lines += [f"  {name} = {report.g(report.shown(name, value))}{report.unit_suffix(name)}"
                  for name, value in result.solution.items()]
    if result.criterion:
        name = result.criterion["name"]
        n = f"  ·  points: {len(result.points)}" if result.points and not points else ""
        lines.append(f"criterion: {name} = {report.g(report.shown(name, result.criterion['value']))}"
                     f"{report.unit_suffix(name)}{n}")
    if points and result.points:
        lines += [""] + report.points_table(result.points)
    h = result.headline()
    if h:
        lines.append(f"payload ratio: {h['payload_ratio']:.7f}  delta-v: {h['delta_v']:.3f} m/s  "
                     f"final mass: {h['final_mass']:.5f} kg  mass ratio: {h['mass_ratio']:.7f}")
    note = report.homotopy_note(result)
    if note:
        lines.append(note)
    extra = getattr(result, "report_lines", None)  # a mode's own printed summary (Monte Carlo statistics)
    if callable(extra):
        lines += extra()
    return lines
