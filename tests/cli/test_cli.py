"""The command line: exit codes, JSON contract, error messages without tracebacks."""

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def cli(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "workbench", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def test_run_example1_writes_the_results_contract(tmp_path, example1_path):
    out = tmp_path / "r.json"
    p = cli("run", str(example1_path), "--json", str(out))
    assert p.returncode == 0, p.stderr
    data = json.loads(out.read_text())
    for key in ("status", "converged", "message", "runs", "trajectories", "iterations", "solution",
                "achieved", "payload_ratio", "delta_v", "final_mass", "timing"):
        assert key in data
    assert data["status"] == "converged" and data["converged"] is True
    assert data["runs"] == len(data["iterations"]) <= 4
    assert abs(data["payload_ratio"] - 0.6285279) < 2e-4  # printed, l. 1748
    assert data["solution"]["costate.lambda_v.x"]["unit"] == "kg s/m"
    assert abs(data["achieved"]["gamma"]["value"] - 30.0) < 0.02  # deg, as entered
    assert data["iterations"][0]["flag"] == "N"
    # the full-output blocks and the phase line of the manual's format are on stdout
    assert "PHASE 1 COMPLETED." in p.stdout and "STEP= 0. + 0." in p.stdout


def test_validate_reports_file_line_key_without_traceback(tmp_path, example1_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(example1_path.read_text().replace("isp: 5000 s", "isp: fast"))
    p = cli("validate", str(bad))
    assert p.returncode == 2
    assert f"{bad}:26: vehicle.stages[1].isp: expected a number or '<number> <unit>', got 'fast'" in p.stderr
    assert "Traceback" not in p.stderr
    p = cli("run", str(bad))
    assert p.returncode == 2 and "Traceback" not in p.stderr


def test_validate_takes_folders_and_patterns_as_run_does(tmp_path, example1_path):
    """A folder is searched for case files and decks, a pattern is expanded; a spec that
    names nothing and a bad case each give a message, and the exit code 2."""
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "good.yaml").write_text(example1_path.read_text())
    (tmp_path / "bad.yaml").write_text(example1_path.read_text().replace("isp: 5000 s", "isp: fast"))
    p = cli("validate", str(tmp_path / "sub"))
    assert p.returncode == 0 and f"{tmp_path / 'sub' / 'good.yaml'}: ok (level1" in p.stdout
    p = cli("validate", str(tmp_path), str(tmp_path / "*.nml"))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert f"{tmp_path / 'sub' / 'good.yaml'}: ok" in p.stdout
    assert f"{tmp_path / 'bad.yaml'}:26: vehicle.stages[1].isp" in p.stderr
    assert f"error: {tmp_path / '*.nml'}: the pattern matches no file" in p.stderr


def test_not_converged_exits_1(tmp_path, example1_path):
    case = tmp_path / "short.yaml"
    case.write_text(example1_path.read_text().replace("  tolerance: 1.0e-4", "  tolerance: 1.0e-4\n  maxnum: 1"))
    p = cli("run", str(case), "--quiet")
    assert p.returncode == 1
    assert "MAXNUM = 1" in p.stdout


def test_plugins_and_quantities_listings():
    p = cli("plugins", "--describe")
    assert p.returncode == 0 and "nbody-rk4" in p.stdout and "eref" in p.stdout
    p = cli("quantities", "--kind", "state")
    assert p.returncode == 0 and "gamma" in p.stdout
