"""The example third-party plugin's analysis mode, case section and exporter, used by the
case in its folder (plugins/example_thirdparty/cases/leo_eclipses.yaml).

Truth: the umbra passage of a circular orbit with the Sun in its plane (beta = 0) in a
cylindrical shadow lasts 2 asin(R_b / r) / (n - w) (the arc where the distance from the
Sun line is below R_b, passed at the orbit's rate n less the Sun's apparent rate w; e.g.
Montenbruck and Gill, *Satellite Orbits*, sec. 3.4.2, with beta = 0); the OEM's states are
those of the circular orbit, r (cos n t, sin n t), and its layout is CCSDS 502.0-B-2's
(sec. 5: header, META_START ... META_STOP, epoch and six numbers in km, km/s).
"""

import ast
import json
import math
import shutil
from pathlib import Path

import pytest

from workbench import cli
from workbench.case import load_case, loads_case
from workbench.case.schema import reference_markdown
from workbench.errors import CaseError
from workbench.registry import default_registry
from workbench.runners import run
from workbench.tui import formspec

PLUGIN = Path(__file__).resolve().parents[2] / "plugins" / "example_thirdparty"
CASE = PLUGIN / "cases" / "leo_eclipses.yaml"
# the case's Earth (point-mass: NBODY's Table I, GM_sun / 332945.6 = 3.98601e14 m^3/s^2), orbit radius, umbra radius
MU, R0, RB = 2.959122083e-4 * 1.495978730e11**3 / 86400.0**2 / 332945.6, 6778137.0, 6378137.0


@pytest.fixture(scope="module")
def installed():
    reg = default_registry()
    assert {"eclipses"} <= set(reg.names("modes")) and "ccsds-oem" in reg.names("exporters"), (
        "the example plugin is not installed: pip install -e plugins/example_thirdparty")


@pytest.fixture(scope="module")
def result(installed, tmp_path_factory):
    folder = tmp_path_factory.mktemp("leo")
    shutil.copy(CASE, folder / CASE.name)  # the OEM file is written next to the case
    case = load_case(folder / CASE.name)
    return case, run(case), folder


def test_the_package_uses_the_plugin_api_only():
    for module in ("eclipses.py", "oem.py", "srp.py", "levenberg.py"):
        tree = ast.parse((PLUGIN / "wb_example" / module).read_text())
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
        assert {m for m in imported if m and m.startswith("workbench")} <= {"workbench.plugin"}, module


def test_the_section_chooses_the_mode_and_is_validated_from_its_declaration(installed):
    text = CASE.read_text()
    at = text.splitlines().index("eclipses:") + 1  # the section's line
    case = loads_case(text, "leo.yaml")
    assert case.mode == "eclipses" and case.structure == "trajectory"  # by EclipseMode.applies
    assert case.sections["eclipses"]["limit"] == 2400.0 and case.inputs["eclipses.limit"] == 2400.0  # 40 min, SI
    assert loads_case(text.replace("eclipses:\n", "mode: eclipses\neclipses:\n"), "leo.yaml").mode == "eclipses"
    with pytest.raises(CaseError) as exc:
        loads_case(text.replace("eclipses:\n", "mode: level2\neclipses:\n"), "leo.yaml")
    assert str(exc.value) == (f"leo.yaml:{at}: mode: the level2 mode does not apply to this case (this case's "
                              "structure is trajectory)")
    with pytest.raises(CaseError) as exc:
        loads_case(text.replace("  limit: 40 min", "  limit: 40 min\n  limits: 1 h"), "leo.yaml")
    assert str(exc.value) == f"leo.yaml:{at + 2}: eclipses.limits: unknown key 'limits' (allowed: limit, min_duration)"
    with pytest.raises(CaseError) as exc:
        loads_case(text.replace("  limit: 40 min", "  limit: -1 min"), "leo.yaml")
    assert str(exc.value) == f"leo.yaml:{at + 1}: eclipses.limit: expected a value > 0 s, got '-1 min'"
    with pytest.raises(CaseError) as exc:  # an unknown top-level key lists the installed sections
        loads_case(text.replace("eclipses:\n", "eclipse:\n"), "leo.yaml")
    message = str(exc.value)
    listed = message[message.index("(allowed: ") + 10:message.rindex(")")].split(", ")
    assert "unknown key 'eclipse'" in message and "eclipses" in listed[listed.index("output") + 1:]


def test_umbra_passages_last_as_the_cylinder_geometry_says(result):
    case, res, _ = result
    assert res.status == "completed" and res.mode == "eclipses"
    n = math.sqrt(MU / R0**3)
    w = 2.0 * math.pi / (365.25 * 86400.0)  # the plugin's Sun circles in a year (its sun_period)
    expected = 2.0 * math.asin(RB / R0) / (n - w)  # 2166.85 s
    block = res.to_json()["eclipses"]
    assert len(block["passages"]) == 3  # three revolutions, each with one night
    for p in block["passages"]:
        assert p["complete"] and abs(p["duration"] - expected) < 0.05  # s: the located events
        # the middle of each passage is where the orbit is opposite the Sun (angle pi + w t)
        assert abs(0.5 * (p["entry"] + p["exit"]) * (n - w) % (2 * math.pi) - math.pi) < 1e-4
    assert block["within_limit"] and abs(block["longest"] - expected) < 0.05 and block["limit"] == 2400.0


def test_the_oem_file_holds_the_circular_orbit(result):
    case, res, folder = result
    path = folder / "leo_eclipses.oem"
    assert res.exports == [{"exporter": "ccsds-oem", "file": str(path)}]
    text = path.read_text()
    lines = text.splitlines()
    assert lines[0] == "CCSDS_OEM_VERS = 2.0" and lines[2] == "ORIGINATOR = WORKBENCH"
    meta = lines[lines.index("META_START") + 1:lines.index("META_STOP")]
    keys = dict(line.split(" = ") for line in meta)
    assert keys == {"OBJECT_NAME": "EXAMPLE-LEO", "OBJECT_ID": "UNKNOWN", "CENTER_NAME": "EARTH",
                    "REF_FRAME": "ICRF", "TIME_SYSTEM": "TDB", "START_TIME": "2030-03-20T12:00:00.000000",
                    "STOP_TIME": "2030-03-20T16:38:20.000000"}  # the epoch plus 16700 s
    rows = [line.split() for line in lines[lines.index("META_STOP") + 2:] if line.strip()]
    flight = res.final_flight
    assert len(rows) == len(set(float(t) for t in flight.t))  # one line per distinct record time
    n = math.sqrt(MU / R0**3)
    from datetime import datetime
    t0 = datetime.fromisoformat("2030-03-20T12:00:00")
    times = [(datetime.fromisoformat(r[0]) - t0).total_seconds() for r in rows]
    assert all(b > a for a, b in zip(times, times[1:]))  # strictly increasing (502.0-B-2 5.2.4)
    for t, r in zip(times, rows):
        x, y, z, vx, vy, vz = (1000.0 * float(v) for v in r[1:])  # km, km/s -> m, m/s
        # 10 m: the case's speed is sqrt(mu / r) rounded to 0.1 mm/s (2 m of along-track drift in
        # 16700 s), radiation pressure (5.9e-9 m/s^2) moves it < 1 m, the microsecond epochs 8 mm
        assert math.hypot(x - R0 * math.cos(n * t), y - R0 * math.sin(n * t)) < 10.0 and z == 0.0
        assert math.hypot(vx + R0 * n * math.sin(n * t), vy - R0 * n * math.cos(n * t)) < 0.01 and vz == 0.0


def test_the_json_has_the_mode_block_and_the_exports(result, tmp_path, capsys):
    _, _, folder = result
    out = tmp_path / "r.json"
    assert cli.main(["run", str(folder / CASE.name), "--json", str(out), "--quiet"]) == 0
    data = json.loads(out.read_text())
    assert data["mode"] == "eclipses" and len(data["eclipses"]["passages"]) == 3
    assert data["exports"][0]["exporter"] == "ccsds-oem"


def test_plugins_listing_form_and_reference_show_it(installed, capsys):
    assert cli.main(["plugins"]) == 0
    listing = capsys.readouterr().out
    assert "  eclipses: eclipse times" in listing and "case section eclipses: limit, min_duration" in listing
    assert "  ccsds-oem: CCSDS OEM 2.0" in listing and "  cannonball-srp: cannonball" in listing
    text = CASE.read_text()
    sections = {s.title: s for s in formspec.build(text, default_registry(), loads_case(text))}
    fields = {f.key: f for s in sections.values() for f in s.fields}
    assert fields["eclipses.limit"].unit == "s" and fields["eclipses.limit"].value == "40 min"
    assert fields["eclipses.min_duration"].default == "0"
    assert fields["model.forces[2].use"].value == "cannonball-srp" and fields["model.forces[2].area"].unit == "m^2"
    assert fields["output.export[1].object_name"].value == "EXAMPLE-LEO"
    assert fields["output.export[1].frame"].choices == ("ICRF", "EME2000", "GCRF", "ECLIPJ2000")
    assert "wb-example-plugin plugin" in sections["Eclipse times"].note
    ref = reference_markdown()
    assert "## Eclipse times: `eclipses`" in ref and "declared by the plugin `wb-example-plugin`" in ref
