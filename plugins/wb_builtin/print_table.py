"""``print-table``: MAESTRO's printed trajectory table as an exporter (``output.export``):
the state at OUT1's print times in a chosen output frame (:mod:`workbench.print_table`).

    output:
      export:
        - {use: print-table, file: lunar_orbit.txt, frame: moon-true-equator, interval: 1 h}
        - {use: print-table, file: tables.txt, frame: eme1950, intervals: ["600 s until 1 d", "1 h"]}
"""

from __future__ import annotations

from workbench.options import IntervalTable, Option

plugin_api = "1.0"

FRAMES = ("icrf", "j2000", "eme1950", "mean-of-date", "true-of-date", "ecliptic-of-date", "moon-true-equator",
          "body-fixed")  # workbench.frames.OUTPUT_FRAMES (not imported here: it loads the compiled frames)


class PrintTable:
    description = ("MAESTRO's printed table (OUT1/OUTPUT): states at fixed print intervals (or the TOUT/DTOUT table) "
                   "in an output frame (KOUTPT), km and km/s, Hermite-interpolated on the records")
    suffix = ".txt"
    options = (
        Option("frame", str, "eme1950", choices=FRAMES,
               description="output frame: icrf, j2000, eme1950, mean-of-date, true-of-date, ecliptic-of-date, "
                           "moon-true-equator, body-fixed (the central body's equator and prime meridian)"),
        Option("interval", float, 0.0, "s", low=0.0, description="a print every interval (0: at every record)"),
        IntervalTable("intervals", default=(), description="OUT1's print table instead of interval: entries "
                      "'DT until T' (the last may be 'DT'), e.g. ['600 s until 1 d', '1 h']"),
        Option("points", int, 3, low=2, high=10, description="records per Hermite interpolation"),
    )

    def __init__(self, frame="eme1950", interval=0.0, intervals=(), points=3):
        if interval and intervals:
            raise ValueError("print-table: give interval or intervals, not both")
        self.frame, self.interval, self.points = frame, float(interval), int(points)
        from workbench.options import parse_intervals

        self.table = parse_intervals(list(intervals)) if intervals else (
            [(self.interval, float("inf"))] if self.interval > 0 else [])

    def text(self, result, case) -> str:
        from workbench import print_table as P

        flight = result.final_flight
        if flight is None or len(flight.t) == 0:
            raise ValueError("the run has no trajectory to print")
        t0, t1 = float(flight.t[0]), float(flight.t[-1])
        times = P.print_times(t0, t1, self.table) if self.table else flight.t
        return P.text(flight, times, self.frame, P.integration_frame(case), self.points, title=case.name)

    def export(self, result, case, path) -> None:
        from pathlib import Path

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.text(result, case))
