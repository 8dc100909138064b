"""Commands that fly nothing never load numba or the engine: their kernels are deferred
(workbench.kernels.jit) until a flight needs them. A fresh interpreter per check is the
only way to see what an import really pulls in; benchmarks/bench_startup.py measures the
time this saves."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EXAMPLE1 = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
HEAVY = ("numba", "scipy", "workbench.engine.flight", "workbench.runners.level1")

PROBE = """
import contextlib, io, json, sys
from workbench.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    codes = [main(["validate", sys.argv[1]]), main(["plugins", "--describe"]), main(["quantities"])]
from workbench.tui.app import make_app
make_app([sys.argv[2]], history_path=None)
print(json.dumps([codes, [m for m in %r if m in sys.modules]]))
""" % (HEAVY,)


def test_commands_that_fly_nothing_load_no_kernels():
    out = subprocess.run([sys.executable, "-c", PROBE, str(EXAMPLE1), str(EXAMPLE1.parent)],
                         capture_output=True, text=True, check=True)
    codes, loaded = json.loads(out.stdout.strip().splitlines()[-1])
    assert codes == [0, 0, 0] and loaded == []


def test_a_run_loads_them_and_flies():
    code = ("import sys; from workbench.cli import main; rc = main(['run', sys.argv[1], '--quiet']); "
            "print(rc, 'numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, str(EXAMPLE1)], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "0 True"
    assert "payload ratio: 0.6285273" in out.stdout
