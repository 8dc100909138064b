"""Commands that fly nothing never load numba or the engine: their kernels are deferred
(workbench.kernels.jit) until a flight needs them. A fresh interpreter per check is the
only way to see what an import really pulls in; benchmarks/bench_startup.py measures the
time this saves."""

from __future__ import annotations

import json
import os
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


VALIDATE = """
import contextlib, io, json, sys
from workbench.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(["validate", sys.argv[1]])
print(json.dumps([code, [m for m in sys.argv[2:] if m in sys.modules]]))
"""


def test_validate_loads_neither_rich_nor_the_package_metadata(tmp_path):
    """Plain lines need no Rich, and the entry points come from the registry's cache (the
    first process writes it, the second reads it), not from importlib.metadata."""
    light = ("rich", "rich.console", "importlib.metadata", "numba", "scipy")
    env = dict(os.environ, WORKBENCH_CACHE_DIR=str(tmp_path))
    runs = [json.loads(subprocess.run([sys.executable, "-c", VALIDATE, str(EXAMPLE1), *light], env=env,
                                      capture_output=True, text=True, check=True).stdout.splitlines()[-1])
            for _ in range(2)]
    assert runs[0][0] == 0 and "importlib.metadata" in runs[0][1]
    assert runs[1] == [0, []]


def test_a_run_loads_them_and_flies():
    code = ("import sys; from workbench.cli import main; rc = main(['run', sys.argv[1], '--quiet']); "
            "print(rc, 'numba' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, str(EXAMPLE1)], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "0 True"
    assert "payload ratio: 0.6285273" in out.stdout


def test_numba_finds_blas_without_the_whole_of_scipy_linalg():
    """The engine hands numba scipy's cython_blas and cython_lapack before numba imports
    (workbench.kernels.jit.preload_blas); a kernel calling LAPACK (np.linalg.solve) still
    compiles and agrees with numpy's own solve."""
    code = """
import sys, numpy as np
import workbench.engine
from numba import njit
print('scipy.linalg' in sys.modules, 'scipy.linalg.cython_lapack' in sys.modules)
f = njit(lambda a, b: np.linalg.solve(a, b))
a = np.array([[4.0, 1.0], [1.0, 3.0]]); b = np.array([1.0, 2.0])
print(float(np.max(np.abs(f(a, b) - np.linalg.solve(a, b)))))
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out[:2] == ["False", "True"]
    assert float(out[2]) < 1e-15  # the same LAPACK routine: equal to rounding


OPEN_TUI = """
import asyncio, json, sys
from workbench.tui.app import make_app
async def main():
    app = make_app([sys.argv[1]], history_path=None)
    async with app.run_test(size=(120, 35)) as pilot:
        await pilot.pause()
        rows = app.main_screen.query_one("#case-table").row_count
    print(json.dumps([rows, [m for m in ("numpy", "numba", "scipy") if m in sys.modules]]))
asyncio.run(main())
"""


def test_the_tui_opens_on_its_case_index_without_numpy(tmp_path):
    """The first opening reads the case files (their mode plugins import numpy); the second
    lists the same cases from the index and imports neither numpy nor numba."""
    env = dict(os.environ, WORKBENCH_CACHE_DIR=str(tmp_path))
    runs = [json.loads(subprocess.run([sys.executable, "-c", OPEN_TUI, str(EXAMPLE1.parent)], env=env,
                                      capture_output=True, text=True, check=True).stdout.splitlines()[-1])
            for _ in range(2)]
    assert runs[0][0] == runs[1][0] == len(list(EXAMPLE1.parent.glob("*.yaml")))
    assert "numpy" in runs[0][1] and runs[1][1] == []
