"""The scripting API (workbench.api): load_case, with_values, run, fly, values with units."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import workbench as wb
from workbench.errors import CaseError
from workbench.runners import run as runner_run

ROOT = Path(__file__).resolve().parents[2]
START = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"


@pytest.fixture(scope="module")
def case():
    return wb.load_case(START)


@pytest.fixture(scope="module")
def result(case):
    return wb.run(case)


def test_import_workbench_is_cheap():
    # the API is served lazily: importing the package loads neither numba nor the runners
    code = "import sys, workbench; print('numba' in sys.modules, 'workbench.runners' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT)
    assert out.stdout.split() == ["False", "False"]
    assert callable(wb.run) and wb.load_case is wb.api.load_case


def test_values_convert_explicitly():
    v = wb.Value(math.pi / 6, "deg")  # 30 degrees by definition of the radian
    assert v.to("deg") == pytest.approx(30.0, abs=1e-12) and v.si == math.pi / 6 and v.shown == v.to("deg")
    assert wb.Value(1.495978730e11, "m").to("au") == pytest.approx(1.0, abs=1e-15)  # NBODY Table I's AU
    with pytest.raises(TypeError, match="converts explicitly"):
        float(v)
    with pytest.raises(ValueError, match="cannot express"):
        v.to("m")
    assert float(wb.Value(0.5, "1")) == 0.5  # plain numbers convert


def test_load_case_takes_a_path_or_text(case):
    again = wb.load_case(START.read_text())
    assert again.inputs == case.inputs and again.file is None


def test_with_values_by_quantity_name_with_units(case):
    changed = case.with_values({"stage[1].isp": "5500 s",
                                "target.theta": "139 deg", "costate.lambda_v.y": 4.5,
                                "forces.point-mass.mu": "1.3e20 m^3/s^2"})
    assert changed.inputs["stage[1].isp"] == 5500.0
    assert next(m.target for m in changed.level1.match if m.quantity == "theta") == pytest.approx(math.radians(139))
    assert changed.inputs["costate.lambda_v.y"] == 4.5  # bare numbers in the quantity's unit (kg s/m)
    assert changed.inputs["forces.point-mass.mu"] == 1.3e20
    assert case.inputs["stage[1].isp"] == 5000.0  # the case itself is unchanged (frozen)
    # the parts keep the lines of the case file (run-time messages name them)
    assert [m.line for m in changed.level1.match] == [m.line for m in case.level1.match] == [43, 44, 45, 46]
    # an input changed in code before is kept
    kept = case.with_inputs(**{"stage[1].mass": 900.0}).with_values({"stage[1].isp": "5100 s"})
    assert kept.inputs["stage[1].mass"] == 900.0 and kept.inputs["stage[1].isp"] == 5100.0


@pytest.mark.parametrize("values, message", [
    ({"stage[1].isp": "-5 s"}, r": vehicle\.stages\[1\]\.isp: expected a value > 0 s, got '-5 s'"),
    ({"stage[1].isp": "5 km"}, r": vehicle\.stages\[1\]\.isp: unit 'km' does not fit a quantity in 's'"),
    ({"stage[1].isp": "fast"}, r": vehicle\.stages\[1\]\.isp: expected a number or '<number> <unit>', got 'fast'"),
    ({"no.such": 1}, r": no\.such: unknown quantity 'no\.such'"),
    ({"r": "1 au"}, r": r: 'r' is not an input of this case \(inputs: forces\.point-mass\.mu, stage\[1\]\.duration"),
])
def test_with_values_refuses_bad_values_with_the_loaders_messages(case, values, message):
    with pytest.raises(CaseError, match=message) as info:
        case.with_values(values)
    assert str(info.value).startswith(str(START) + ": ")


def test_run_gives_the_json_contracts_fields_with_units(case, result):
    raw = runner_run(case)
    assert result.to_json()["solution"] == raw.to_json()["solution"]
    data = json.loads(result.json_text())
    assert result.status == data["status"] == "converged" and result.runs == data["runs"] == 3
    # NBODY Example 1's start problem: payload ratio 0.6285279, DELV 22769.807 m/s (TN D-7543 l. 1748)
    assert result.payload_ratio.to("1") == pytest.approx(0.6285279, abs=5e-5)
    assert result.delta_v.to("m/s") == pytest.approx(22769.807, abs=1.0)
    assert result.delta_v.to("km/s") == pytest.approx(data["delta_v"] / 1e3, rel=1e-15)
    # display units are the JSON's, SI is one call away, angles included
    for name, item in data["solution"].items():
        assert result.solution[name].shown == pytest.approx(item["value"], rel=1e-15)
        assert result.solution[name].unit == item["unit"]
    gamma = result.achieved["gamma"]
    assert gamma.value.unit == "deg" and gamma.value.shown == pytest.approx(data["achieved"]["gamma"]["value"])
    assert gamma.target.to("rad") == pytest.approx(math.radians(30.0), abs=1e-15)
    assert gamma.value.to("deg") == pytest.approx(30.0, abs=1e-3)  # matched to the tolerance (l. 1748)
    assert [it["run"] for it in result.iterations] == [1, 2, 3]
    assert result.stages[0]["delta_v"].to("m/s") == pytest.approx(data["stages"][0]["delta_v"])


def test_every_key_of_the_contract_is_a_field(result, example1_grid_text):
    from dataclasses import fields

    names = {f.name for f in fields(wb.Result)}
    grid = wb.run(wb.load_case(example1_grid_text(1)))
    for r in (result, grid):
        # an analysis mode's block is written under the mode's name: Result.block
        keys = set(r.to_json()) - ({r.mode} if r.block else set())
        assert keys <= names, keys - names
    assert [p.grid_index for p in grid.points[:2]] == [(0, 0), (0, 1)]
    assert grid.points[6].payload_ratio.to("1") == pytest.approx(0.6285279, abs=5e-5)  # l. 1748


def test_run_stops_on_request(case):
    import threading

    stop = threading.Event()
    seen = []

    def observer(event):  # the first one-line record asks the run to stop
        seen.append(event)
        stop.set()

    r = wb.run(case, observer=observer, stop=stop)
    assert r.status == "cancelled" and r.runs == 1 == len(seen) and r.trajectories >= 1
    assert r.solution  # the best trajectory so far is kept


def test_fly_one_trajectory_quantities_by_name_and_csv(case, tmp_path, result):
    tr = wb.fly(case)
    flight = tr.flight
    assert tr.ok and len(tr) == len(flight.t)
    assert np.array_equal(tr["r"].si, flight.series("r")) and tr["gamma"].unit == "deg"
    assert tr["mass"].to("kg")[0] == 1000.0  # VMASS
    assert tr.final("mass").to("kg") == flight.final_mass
    # the case's own LAMDA ("correct solution values", l. 1646-1666) flies the manual's optimum
    assert tr.final("payload_ratio").to("1") == pytest.approx(0.6285279, abs=5e-3)
    changed = wb.fly(case, {"stage[1].isp": "6000 s"})
    # the engine burns from the start: m = m0 - T/(g0 Isp) t with T = (T/W) m0 g0 (TW = 2e-4, m0 = 1000 kg)
    t1 = changed.time.si[1]
    assert changed["mass"].to("kg")[1] == pytest.approx(1000.0 - 2e-4 * 1000.0 / 6000.0 * t1, abs=1e-9)
    tr.write_csv(tmp_path / "t.csv", ["r", "v", "mass"], units={"r": "au"})
    lines = (tmp_path / "t.csv").read_text().splitlines()
    assert lines[0] == "stage,time [d],r [au],v [m/s],mass [kg]" and len(lines) == len(tr) + 1
    last = [float(x) for x in lines[-1].split(",")]
    assert last[1] == pytest.approx(500.0) and last[2] == pytest.approx(tr["r"].to("au")[-1], rel=1e-15)


def test_dense_output_and_interpolation():
    # RK8(7) at 1e-12: the two flights (with and without interval records) agree to 1.5 m in r
    text = re.sub(r"  integrator:\n(    .*\n)+", "  integrator: {use: dp87, rtol: 1.0e-12, atol: 1.0e-12}\n",
                  START.read_text())
    case = wb.load_case(text)
    plain, dense = wb.fly(case), wb.fly(case, interval="1 d")
    days = dense.time.to("d")
    assert len(dense) > 500 and np.all(np.isin(np.arange(0.0, 501.0), np.round(days, 9)))
    assert abs(plain.final("r").si - dense.final("r").si) < 10.0  # m
    # the spline through the plain flight's ~50 records (about 10 d apart) at the 1-day
    # records: measured 1.1e8 m in r (1.6e-4 of it) and 1.4e-8 kg in mass
    t = dense.time
    assert np.nanmax(np.abs(plain.at("r", t).si - dense["r"].si)) < 2e8
    assert np.nanmax(np.abs(plain.at("mass", t).si - dense["mass"].si)) < 1e-6
    assert np.array_equal(plain.at("r", plain.time).si, plain["r"].si)  # exact at the records
    with pytest.raises(CaseError, match=r"interval: expected a value > 0 s"):
        wb.fly(case, interval="0 d")
