"""An analysis mode with its own case section: the eclipses (umbra passages) of a trajectory.

MAESTRO lists the shadow times of a flight (CR-132910, its shadow program); this mode
does the simplest part of that for the cannonball-srp force of this package: it runs the
case's own problem (one trajectory, or the level-1 solution, through
:func:`workbench.plugin.run_structure`), then reads the umbra crossings that force
declares as located switch events (tag ``shadow``) off the final trajectory and lists the
passages through the umbra, their durations and the longest, against the ``limit`` the
case gives (a battery's endurance, say).

The case opts in with its section, declared here and nowhere else::

    eclipses:
      limit: 40 min        # the longest passage allowed (the input quantity eclipses.limit)
      min_duration: 0 s    # shorter passages are left out of the list

The loader validates the section from this declaration, the TUI form shows its fields,
``workbench validate --reference`` documents it, and a case with an ``eclipses:`` section
(and the cannonball-srp force) runs in this mode without naming it (``applies``), or by
``mode: eclipses``. (Named so as not to take ``shadow``, the name a built-in MAESTRO
shadow mode would want.)
"""

from __future__ import annotations

from workbench.plugin import Key, Section, run_structure

plugin_api = "1.0"  # the workbench.plugin version this is written for (the registry checks it)

SECTION = Section("eclipses", "Eclipse times", (
    Key("limit", unit="s", low=0.0, strict_low=True, required=True, quantity="eclipses.limit",
        doc="the longest umbra passage allowed"),
    Key("min_duration", unit="s", low=0.0, default=0.0, doc="passages shorter than this are not listed"),
), doc="Umbra passages of the final trajectory, from the located umbra events of the cannonball-srp force.",
    owner="wb-example-plugin", quantities=("eclipses.limit",), template="{limit: 40 min}")


def passages(flight) -> list[tuple[float, float, bool]]:
    """(entry, exit, closed) times (s) of the umbra passages of a flight: the umbra events
    toggle the lit flag from its value at the first record; a passage still open at the
    end is closed there (``closed`` False), one open at the start begins there."""
    lit = flight.value_at(0, "srp.lit") > 0.5
    times = sorted(float(t) for t in flight.event_times("shadow"))
    out, entered = [], None if lit else float(flight.t[0])
    for t in times:
        if entered is None:
            entered = t
        else:
            out.append((entered, t, True))
            entered = None
    if entered is not None:
        out.append((entered, float(flight.t[-1]), False))
    return out


class EclipseMode:
    """The case's own problem, then its final trajectory's umbra passages."""

    description = "eclipse times: the umbra passages of the final trajectory (example third-party mode)"
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "eclipses" in case.sections and any(f.name == "cannonball-srp" for f in case.forces)

    def run(self, case, registry, observer=None, should_stop=None):
        result = run_structure(case, registry, observer, should_stop)
        result.mode = "eclipses"
        flight = result.final_flight
        if flight is None or not flight.ok:
            result.message += "; no trajectory to look for shadows in"
            return result
        spec = case.sections["eclipses"]
        limit = case.inputs.get("eclipses.limit", spec["limit"])
        listed = [(a, b, closed) for a, b, closed in passages(flight) if b - a >= spec["min_duration"]]
        longest = max((b - a for a, b, _ in listed), default=0.0)
        result.block = {
            "passages": [{"entry": a, "exit": b, "duration": b - a, "complete": closed} for a, b, closed in listed],
            "total": sum(b - a for a, b, _ in listed), "longest": longest, "limit": limit,
            "within_limit": longest <= limit, "unit": "s"}
        verdict = "within" if longest <= limit else "beyond"
        result.message += (f"; {len(listed)} umbra passages, the longest {longest / 60:.2f} min, {verdict} the "
                           f"limit of {limit / 60:.2f} min")
        return result
