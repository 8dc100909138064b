"""MAESTRO's printed tables (OUT1/OUTPUT, CR-132910 l. 6490-6524; KOUTPT frames) as the
``print-table`` exporter: print times, the output frames, the file a case writes.

Oracles: the print times written out by hand from OUT1's rule (eq. (1), TDUM = TOUTL +
DTOUT(i)); the integrated states at print records turned by workbench.frames' matrices
(themselves checked against pyerfa in tests/kernels/test_frames.py); pyerfa's IAU 1976/1980
precession-nutation (pnm80, pmat76) and frame bias (bp00) for the of-date and J2000 rows;
central differences of the printed positions for the printed velocities."""

import math
from pathlib import Path

import erfa
import numpy as np
import pytest

from workbench import frames, print_table as P
from workbench.api import load_case, run
from workbench.case import loads_case
from workbench.errors import CaseError
from workbench.kernels.layout import REC_PRINT
from workbench.options import parse_intervals

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "maestro" / "lunar_orbit_tables.yaml"
HOUR = 3600.0


def test_print_times_follow_out1():
    """One row: exactly t0 + k DT and the end; the table '1 h until 1 d', '3 h': hourly to
    24 h, then every 3 h from there (the switch at the first print past TOUT), and the end."""
    t = P.print_times(0.0, 10 * 600.0 + 17.0, [(600.0, math.inf)])
    assert np.array_equal(t, np.array([600.0 * k for k in range(11)] + [6017.0]))
    table = parse_intervals(["1 h until 1 d", "3 h"])
    assert table == [(HOUR, 86400.0), (3 * HOUR, math.inf)]
    t = P.print_times(0.0, 2 * 86400.0, table)
    expected = [HOUR * k for k in range(25)] + [86400.0 + 3 * HOUR * k for k in range(1, 9)]
    assert np.array_equal(t, np.array(expected))
    for bad, msg in ((["fast"], r"intervals\[1\]"), (["1 h until 2 h", "1 h until 1 h"], "increase"),
                     (["1 h", "2 h until 3 h"], "only the last"), (["0 s"], "> 0")):
        with pytest.raises(ValueError, match=msg):
            parse_intervals(bad)


def _flight(interval="3 h"):
    text = CASE.read_text().replace("    - duration: 2 d", "    - duration: 1 d")
    text = text.replace("output:\n", f"output:\n  interval: {interval}\n")
    case = loads_case(text, str(CASE))
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry

    fl = FlightModel(case, default_registry()).fly(dict(case.inputs))
    assert fl.ok, fl.message
    return case, fl


@pytest.mark.parametrize("frame", frames.OUTPUT_FRAMES)
def test_rows_are_the_rotated_integrated_states(frame):
    """At the print records (the integrator stopped there), each row is M(t) E y of the
    record, E: ICRF -> EME1950 and M(t) the frame's matrix at the date, within 1e-6 m; the
    printed velocity is the derivative of the printed position (the fourth-order central
    difference of rows 5 s apart) within 1e-6 m/s (measured 3.6e-8 to 1.8e-7), in the
    lunar body frame within 5e-5 m/s (measured 2.4e-5: the frame's angles step by 1e-10 rad
    every 7.5 s or so, 4e-5 m/s over 5 s at 2000 km), and |r| is kept to 1e-8 relative (NUTAIT's
    printed nutation matrix is first order in the angles: true-of-date and body-fixed rows
    stretch |r| by 2.3e-9, 5 mm at 2100 km; the other frames keep it to rounding)."""
    case, fl = _flight()
    printed = np.flatnonzero(fl.kind == REC_PRINT)
    ts = fl.t[printed]
    rows, centers = P.rows(fl, ts, frame, "icrf")
    assert set(centers) == {"moon"}
    for t, y, row in zip(ts, fl.y[printed], rows):
        mjd = frames.mjd_from_tdb_seconds(fl.epoch + t)
        M = frames.output_matrix(frame, mjd, "moon") @ frames.ICRF_TO_EME1950
        assert np.linalg.norm(row[:3] - M @ y[:3]) < 1e-6
        assert abs(np.linalg.norm(row[:3]) - np.linalg.norm(y[:3])) < 1e-8 * np.linalg.norm(y[:3])
    x = [P.rows(fl, ts[1:-1] + h, frame, "icrf")[0][:, :3] for h in (-10.0, -5.0, 5.0, 10.0)]
    fd = (x[0] - 8.0 * x[1] + 8.0 * x[2] - x[3]) / (12.0 * 5.0)
    assert np.abs(rows[1:-1, 3:] - fd).max() < (5e-5 if frame == "body-fixed" else 1e-6)


def test_of_date_and_j2000_rows_against_erfa():
    """The rows against pyerfa's IAU 1976/1980 models applied to the ICRF states: j2000 =
    bp00's frame bias within 1e-6 m; mean-of-date (MAESTRO's precession from B1950 through
    JPL's B1950 -> J2000) against pmat76 (ICRF -> mean of date), true-of-date against pnm80,
    within 5 m at the 2000 km of the lunar orbit (measured 2.9 m and 2.2 m: the 1.13
    arcsec/century drift of the printed precession from IAU 1976 since 1950 and the
    abridged nutation, tests/kernels/test_frames.py)."""
    case, fl = _flight()
    printed = np.flatnonzero(fl.kind == REC_PRINT)
    ts, ys = fl.t[printed], fl.y[printed, :3]
    j2000, _ = P.rows(fl, ts, "j2000", "icrf")
    mean, _ = P.rows(fl, ts, "mean-of-date", "icrf")
    true, _ = P.rows(fl, ts, "true-of-date", "icrf")
    worst = {"mean": 0.0, "true": 0.0}
    for k, (t, y) in enumerate(zip(ts, ys)):
        jd = 2451545.0 + (fl.epoch + t) / 86400.0
        rb = erfa.bp00(jd, 0.0)[0]
        assert np.linalg.norm(j2000[k, :3] - rb @ y) < 1e-6
        worst["mean"] = max(worst["mean"], np.linalg.norm(mean[k, :3] - erfa.pmat76(jd, 0.0) @ y))
        worst["true"] = max(worst["true"], np.linalg.norm(true[k, :3] - erfa.pnm80(jd, 0.0) @ y))
    print("of-date rows vs erfa (m):", worst)
    assert worst["mean"] < 5.0 and worst["true"] < 5.0


def test_the_case_writes_its_tables(tmp_path):
    """cases/maestro/lunar_orbit_tables.yaml (copied to a scratch folder) writes its two
    tables: the lunar-true-equator one at 1 h to 24 h then 3 h (33 rows), the EME1950 one
    every 6 h (9 rows); the numbers read back equal P.rows to the printed digits (1e-6 km,
    1e-9 km/s)."""
    case_file = tmp_path / CASE.name
    case_file.write_text(CASE.read_text())
    case = load_case(case_file)
    result = run(case)
    assert result.status == "completed", result.message
    assert [Path(e["file"]).name for e in result.exports] == ["lunar_orbit_tables_moon.txt",
                                                               "lunar_orbit_tables_eme1950.txt"]
    fl = result.raw.final_flight
    for name, frame, n in (("moon", "moon-true-equator", 33), ("eme1950", "eme1950", 9)):
        lines = [ln for ln in (tmp_path / "results" / f"lunar_orbit_tables_{name}.txt").read_text().splitlines()
                 if not ln.startswith("#")]
        assert len(lines) == n
        data = np.array([[float(x) for x in ln.split()[3:9]] for ln in lines])
        t = np.array([float(ln.split()[0]) for ln in lines])
        rows, _ = P.rows(fl, t, frame, "icrf")
        assert np.abs(data[:, :3] - rows[:, :3] / 1e3).max() <= 1e-6
        assert np.abs(data[:, 3:] - rows[:, 3:] / 1e3).max() <= 1e-9


def test_bad_print_table_options():
    """An unknown frame is a case error naming the export's key; two print schedules or a
    bad table entry are named in the run's message (the trajectory is kept)."""
    text = CASE.read_text().replace("frame: moon-true-equator", "frame: selenographic")
    with pytest.raises(CaseError, match=r"output.export\[1\].*frame"):
        loads_case(text, str(CASE))
    with pytest.raises(ValueError, match="interval or intervals"):
        from wb_builtin.print_table import PrintTable

        PrintTable(interval=60.0, intervals=["1 h"])
