"""An exporter: the trajectory as a CCSDS Orbit Ephemeris Message (OEM) in KVN form.

The format is CCSDS 502.0-B-2 (Orbit Data Messages, Blue Book, 2009; issue 3, 2023, keeps
the OEM's KVN layout): a header (``CCSDS_OEM_VERS``, ``CREATION_DATE``, ``ORIGINATOR``),
then per segment a metadata block between ``META_START`` and ``META_STOP``
(``OBJECT_NAME``, ``OBJECT_ID``, ``CENTER_NAME``, ``REF_FRAME``, ``TIME_SYSTEM``,
``START_TIME``, ``STOP_TIME``) and the ephemeris lines ``epoch x y z x_dot y_dot z_dot`` in
km and km/s, epochs strictly increasing within a segment. A new segment starts wherever
the trajectory's central body changes (an origin shift at a sphere of influence).

Epochs are TDB: the case's ``epoch`` plus the flight time; a case without an epoch is
written from J2000 (2000-01-01T12:00:00 TDB), and a COMMENT says so. The workbench does
not know the orientation of a two-body case's axes: ``frame`` names it (ICRF by default;
a case with ``model.ephemeris`` frame ecliptic is in the ecliptic of J2000, which the
SANA registry has no name for: the COMMENT then says so).
"""

from __future__ import annotations

import datetime as _dt

from workbench.plugin import Option

plugin_api = "1.0"  # the workbench.plugin version this is written for (the registry checks it)

J2000_TDB = 0.0  # the workbench's time origin: TDB seconds past J2000


def _epoch(tdb_s: float) -> str:
    """An OEM epoch (``YYYY-MM-DDThh:mm:ss.ffffff``) of TDB seconds past J2000, in TDB:
    J2000 is 2000-01-01T12:00:00 TDB, and TDB has no leap seconds, so the calendar is plain."""
    t = _dt.datetime(2000, 1, 1, 12) + _dt.timedelta(seconds=tdb_s)
    return t.strftime("%Y-%m-%dT%H:%M:%S.%f")


class CcsdsOem:
    description = "CCSDS OEM 2.0 (502.0-B-2) ephemeris file in KVN form, km and km/s, TDB (example exporter)"
    suffix = ".oem"
    options = (
        Option("object_name", str, "", description="OBJECT_NAME (default: the case's name)"),
        Option("object_id", str, "UNKNOWN", description="OBJECT_ID (an international designator, if any)"),
        Option("originator", str, "WORKBENCH", description="ORIGINATOR"),
        Option("frame", str, "ICRF", choices=("ICRF", "EME2000", "GCRF", "ECLIPJ2000"),
               description="REF_FRAME: the orientation of the case's axes"),
    )

    def __init__(self, object_name="", object_id="UNKNOWN", originator="WORKBENCH", frame="ICRF"):
        self.object_name, self.object_id, self.originator, self.frame = object_name, object_id, originator, frame

    def text(self, result, case) -> str:
        flight = result.final_flight
        if flight is None or not flight.ok or len(flight.t) == 0:
            raise ValueError("the run has no trajectory to write")
        epoch0 = flight.epoch if flight.epoch is not None else J2000_TDB
        lines = ["CCSDS_OEM_VERS = 2.0",
                 f"CREATION_DATE = {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%dT%H:%M:%S')}",
                 f"ORIGINATOR = {self.originator}", ""]
        if flight.epoch is None:
            lines.insert(1, "COMMENT the case has no epoch: flight time counted from J2000 (TDB)")
        segments: list[list[int]] = []
        for i in range(len(flight.t)):
            if not segments or flight.center_at(i) != flight.center_at(segments[-1][-1]):
                segments.append([i])
            elif flight.t[i] > flight.t[segments[-1][-1]]:
                segments[-1].append(i)
            else:  # a record at the same time (an event, a stage's end): the later state
                segments[-1][-1] = i
        for seg in segments:
            first, last = epoch0 + float(flight.t[seg[0]]), epoch0 + float(flight.t[seg[-1]])
            lines += ["META_START", f"OBJECT_NAME = {self.object_name or case.name}",
                      f"OBJECT_ID = {self.object_id}", f"CENTER_NAME = {flight.center_at(seg[0]).upper()}",
                      f"REF_FRAME = {self.frame}", "TIME_SYSTEM = TDB", f"START_TIME = {_epoch(first)}",
                      f"STOP_TIME = {_epoch(last)}", "META_STOP", ""]
            for i in seg:
                y = flight.y[i]
                lines.append(_epoch(epoch0 + float(flight.t[i])) + " " +
                             " ".join(f"{v / 1000.0: .15e}" for v in y[0:6]))
            lines.append("")
        return "\n".join(lines)

    def export(self, result, case, path) -> None:
        text = self.text(result, case)
        with open(path, "w", encoding="ascii") as f:
            f.write(text)
