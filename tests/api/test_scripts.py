"""The example scripts of cases/scripts run as a user runs them; the 3 x 3 study gives the
same points on a process pool, in one process and on a local Dask cluster."""

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = ROOT / "cases" / "scripts"


def script(name, *args, timeout=300):
    out = subprocess.run([sys.executable, str(SCRIPTS / name), *map(str, args)], capture_output=True, text=True,
                         cwd=ROOT, timeout=timeout, env=dict(os.environ))
    assert out.returncode == 0, out.stderr[-3000:]
    return out.stdout


def test_run_and_change(tmp_path):
    text = script("run_and_change.py", "--json", tmp_path / "r.json")
    rows = json.loads((tmp_path / "r.json").read_text())
    printed, changed = rows.values()
    assert "converged in 3 runs" in text
    # NBODY Example 1's start problem: payload ratio 0.6285279, DELV 22769.807 m/s (l. 1748)
    assert printed["payload_ratio"] == pytest.approx(0.6285279, abs=5e-5)
    assert printed["delta_v_km_s"] == pytest.approx(22.769807, abs=1e-3)
    assert printed["gamma_deg"] == pytest.approx(30.0, abs=1e-3) and changed["gamma_deg"] == pytest.approx(30.0, abs=1e-2)
    # a higher Isp to a 1 deg longer arc: more payload (the study below has both neighbours)
    assert changed["status"] == "converged" and changed["payload_ratio"] > printed["payload_ratio"]


def test_fly_to_csv(tmp_path):
    text = script("fly_to_csv.py", tmp_path / "f.csv", "--interval", "1 d")
    rows = list(csv.DictReader((tmp_path / "f.csv").open()))
    assert list(rows[0]) == ["stage", "time [d]", "r [au]", "v [km/s]", "gamma [deg]", "theta [deg]", "mass [kg]",
                             "kappa"]
    days = [float(r["time [d]"]) for r in rows]
    assert days[0] == 0.0 and days[-1] == pytest.approx(500.0)
    assert set(range(501)) <= {round(d, 6) for d in days}  # one record a day at least
    # departure from the circular 1 AU orbit (initial_state of the case): r = 1 AU, v = 29.7847 km/s
    assert float(rows[0]["r [au]"]) == pytest.approx(1.0, abs=1e-6)
    assert float(rows[0]["v [km/s]"]) == pytest.approx(29.7847, abs=1e-9)
    assert f"{len(rows)} records over 500.0 d" in text


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    folder = tmp_path_factory.mktemp("study")
    out = {}
    for executor in ("processes", "inline", "dask"):
        text = script("study_isp_theta.py", "--executor", executor, "--json", folder / f"{executor}.json")
        out[executor] = (text, json.loads((folder / f"{executor}.json").read_text()))
    return out


def test_the_study_is_the_same_on_every_executor(studies):
    pool, inline, dask = (studies[k][1] for k in ("processes", "inline", "dask"))
    assert len(pool) == 9 and all(p["converged"] for p in pool)
    assert pool == inline == dask  # every field of every point, the floats bit for bit


def test_the_study_streams_points_and_matches_the_manual(studies):
    text, points = studies["processes"]
    assert text.count("payload ratio") == 9 and "9 of 9 points converged" in text
    # the centre is Example 1's start problem: payload ratio 0.6285279 (l. 1748)
    centre = next(p for p in points if p["grid_index"] == [1, 1])
    assert centre["parameters"]["stage[1].isp"]["value"] == 5000.0
    assert centre["payload_ratio"] == pytest.approx(0.6285279, abs=5e-5)
    # the points finished in the order the warm starts allow: the centre first, a corner after
    # its neighbours
    lines = [ln for ln in text.splitlines() if "payload ratio" in ln]
    assert "5000 s, theta 138.0" in lines[0]
