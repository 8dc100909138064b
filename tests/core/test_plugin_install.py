"""The example plugin installed with pip into a fresh virtual environment, as a plugin's
user would: before the install `workbench plugins` lacks it; after, it lists its force,
mode (with its case section), exporter and solver; a run of the case in its folder uses
them; and the TUI's form shows its section and options (a Textual pilot).

The fresh environment sees the dev environment's third-party packages through a folder of
links (not the workbench nor the plugin, which it installs itself: the workbench editable
from this checkout with --no-deps --no-build-isolation, so its compiled kernels' cache is
reused; the plugin from a copy of its folder, a regular install)."""

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
PLUGIN = ROOT / "plugins" / "example_thirdparty"
OWN = ("trajectory_workbench", "wb_example", "__editable__", "wb_builtin", "workbench", "distutils-precedence")


def _run(args, **kw):
    done = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=300, **kw)
    assert done.returncode == 0, f"{args}: {done.returncode}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return done.stdout


def test_pip_install_into_a_fresh_environment(tmp_path):
    t0 = time.perf_counter()
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", venv])
    python = venv / "bin" / "python"
    site = Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).strip())
    deps = tmp_path / "deps"
    deps.mkdir()
    for entry in Path(sysconfig.get_paths()["purelib"]).iterdir():
        if not entry.name.startswith(OWN) and entry.suffix != ".pth":
            (deps / entry.name).symlink_to(entry)
    (site / "dev_dependencies.pth").write_text(f"{deps}\n")
    env = dict(os.environ, PIP_DISABLE_PIP_VERSION_CHECK="1")
    env.pop("PYTHONPATH", None)
    pip = [python, "-m", "pip", "install", "-q"]
    # setuptools >= 70.1 builds wheels without the wheel package (the dev environment has neither)
    _run(pip + ["setuptools>=70.1"], env=env)
    _run(pip + ["--no-deps", "--no-build-isolation", "-e", ROOT], env=env)
    workbench = venv / "bin" / "workbench"
    before = _run([workbench, "plugins"], env=env)
    assert "cannonball-srp" not in before and "ccsds-oem" not in before  # only what it installed
    copy = tmp_path / "example_thirdparty"
    shutil.copytree(PLUGIN, copy, ignore=shutil.ignore_patterns("*.egg-info", "build", "__pycache__"))
    _run(pip + ["--no-deps", "--no-build-isolation", copy], env=env)
    where = _run([python, "-c", "import wb_example; print(wb_example.__file__)"], env=env)
    assert where.startswith(str(site))  # the installed copy, not the checkout's
    installed = time.perf_counter() - t0

    listing = _run([workbench, "plugins"], env=env)
    for line in ("  cannonball-srp: cannonball solar radiation pressure", "  eclipses: eclipse times",
                 "      case section eclipses: limit, min_duration", "  ccsds-oem: CCSDS OEM 2.0",
                 "  levenberg-marquardt: Levenberg-Marquardt"):
        assert line in listing, line
    assert "broken" not in listing

    cases = tmp_path / "cases"
    cases.mkdir()
    shutil.copy(PLUGIN / "cases" / "leo_eclipses.yaml", cases)
    out = _run([workbench, "run", cases / "leo_eclipses.yaml", "--json", tmp_path / "r.json", "--quiet"], env=env)
    result = json.loads((tmp_path / "r.json").read_text())
    assert result["mode"] == "eclipses" and result["status"] == "completed"
    assert len(result["eclipses"]["passages"]) == 3 and result["eclipses"]["within_limit"]
    assert (cases / "leo_eclipses.oem").read_text().startswith("CCSDS_OEM_VERS = 2.0\n")
    assert "umbra passages" in out

    seen = json.loads(_run([python, ROOT / "tests" / "core" / "plugin_form_pilot.py", cases], env=env,
                           cwd=tmp_path).splitlines()[-1])
    fields = seen["fields"]
    assert "Eclipse times" in seen["titles"] and seen["mode"] == "eclipses"
    assert fields["eclipses.limit"]["unit"] == "s" and fields["eclipses.limit"]["value"] == "40 min"
    assert fields["model.forces[2].reflectivity"]["value"] == "1.3"  # the force plugin's options
    assert fields["output.export[1].frame"]["choices"] == ["ICRF", "EME2000", "GCRF", "ECLIPJ2000"]
    assert seen["edited"] and seen["error"] is None  # typed into the plugin's field, validated
    print(f"fresh environment and installs: {installed:.1f} s, all: {time.perf_counter() - t0:.1f} s")
