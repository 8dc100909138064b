"""Start-up time of the commands, warm (kernels compiled and cached, files in the page cache).

Prints, measured in this run, the median wall time of a fresh process for each of:

* ``workbench --help``, ``validate`` (Example 1), ``plugins``, ``quantities``: commands that
  fly nothing (the issue's target: at most 0.3 s each);
* opening the TUI on ``cases/`` until its first screen is drawn, headless (target 0.3 s);
* ``workbench run`` of NBODY Example 1's start problem, everything included (target 0.5 s);

and next to each the time of ``python -c pass``, ``import numpy`` and ``import numba``, so
the figures read as ratios on this machine: what the interpreter itself costs, the floor
of any command that reads a case (numpy), and what loading numba alone would cost if a
command pulled it in. Two floors stand under the targets: a process that calls one cached
numba kernel (what any flight costs before it flies) and a bare Textual app with seven
tabs, a 28-row table and a footer (what any Textual first screen costs). Besides the wall
time, the CPU time (user + system) of each process is given: on a machine shared with
other work it varies much less than the wall time.

"Warm" means: kernels compiled and cached, files in the page cache, and Python's bytecode
cached. The bytecode goes to a temporary folder (PYTHONPYCACHEPREFIX), also where the
environment sets PYTHONDONTWRITEBYTECODE, because an installed package has its bytecode
compiled at installation. Usage: python benchmarks/bench_startup.py [repeats] [BASELINE]

BASELINE, a folder holding another version of this repository (``git archive REV | tar -x
-C DIR``), adds each workbench command run from there (``PYTHONPATH`` puts its workbench
and plugins before the installed ones; the entry points are the installed ones), so an
earlier version and this one are measured under the same machine load.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE1 = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
TUI = """
import asyncio
from workbench.tui.app import make_app
async def main():
    app = make_app(["cases"], history_path=None)
    async with app.run_test(size=(120, 35)) as pilot:
        await pilot.pause()
asyncio.run(main())
"""

# The floors under the targets, on this machine: the least a Textual app with tabs, a table
# and a footer costs to draw its first screen, and the least a process that calls one cached
# numba kernel costs (numpy; numba, through workbench.kernels.jit with its BLAS preload;
# numba's one-time set-up of its typing and lowering registries and its pass over the
# installed packages' extension entry points on the first dispatcher; numba's typing of an
# array argument, which imports numpy.ma; the cache file's load).
BARE_TUI = """
import asyncio
from textual.app import App
from textual.widgets import DataTable, Footer, Static, TabbedContent, TabPane
class Bare(App):
    def compose(self):
        with TabbedContent():
            for i, name in enumerate(("Cases", "Edit", "Runs", "Results", "Output", "Plots", "Plugins")):
                with TabPane(f"{i + 1} {name}"):
                    yield DataTable() if i == 0 else Static(name)
        yield Footer()
    def on_mount(self):
        table = self.query_one(DataTable)
        table.add_columns("File", "Kind", "Last result", "Name")
        for i in range(28):
            table.add_row(f"case{i}.yaml", "level 1", "", f"case {i}")
async def main():
    async with Bare().run_test(size=(120, 35)) as pilot:
        await pilot.pause()
asyncio.run(main())
"""
KERNEL_DIR = Path(tempfile.gettempdir()) / "workbench-bench-kernel"
ONE_KERNEL = f"""
import sys
sys.path.insert(0, {str(KERNEL_DIR)!r})
import numpy as np
import one_kernel
one_kernel.twice(np.ones(3))
"""


def write_kernel() -> None:
    KERNEL_DIR.mkdir(exist_ok=True)
    (KERNEL_DIR / "one_kernel.py").write_text(
        "from workbench.kernels.jit import njit\n\n\n@njit(cache=True)\ndef twice(x):\n    return 2.0 * x[0]\n")


COMMANDS = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "import numpy": [sys.executable, "-c", "import numpy"],
    "import numba": [sys.executable, "-c", "import numba"],
    "floor: one cached numba kernel": [sys.executable, "-c", ONE_KERNEL],
    "floor: bare Textual app, first screen": [sys.executable, "-c", BARE_TUI],
    "workbench --help": [sys.executable, "-m", "workbench", "--help"],
    "workbench validate EXAMPLE1": [sys.executable, "-m", "workbench", "validate", str(EXAMPLE1)],
    "workbench plugins": [sys.executable, "-m", "workbench", "plugins"],
    "workbench quantities": [sys.executable, "-m", "workbench", "quantities"],
    "TUI first screen": [sys.executable, "-c", TUI],
    "workbench run EXAMPLE1": [sys.executable, "-m", "workbench", "run", str(EXAMPLE1), "--quiet"],
}
TARGETS = {"workbench --help": 0.3, "workbench validate EXAMPLE1": 0.3, "workbench plugins": 0.3,
           "workbench quantities": 0.3, "TUI first screen": 0.3, "workbench run EXAMPLE1": 0.5}


ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
ENV.update(COLUMNS="120", PYTHONPYCACHEPREFIX=str(Path(tempfile.gettempdir()) / "workbench-bench-pycache"))


def wall(cmd) -> tuple[float, float]:
    """(wall time, CPU time) of one fresh process, in seconds."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=ENV)
    elapsed = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return elapsed, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


BOOT = """
import os, runpy, sys
# the working directory (this checkout) would come before PYTHONPATH
sys.path[:] = [p for p in sys.path if p not in ("", os.getcwd())]
if sys.argv[1] == "-m":
    sys.argv = ["workbench", *sys.argv[3:]]
    runpy.run_module("workbench", run_name="__main__", alter_sys=True)
else:
    exec(sys.argv[2])
"""


def with_baseline(folder: str) -> None:
    """Add each workbench command as run from ``folder`` (see the module text)."""
    base = Path(folder).resolve()
    path = os.pathsep.join(str(p) for p in (base, base / "plugins", base / "plugins" / "example_thirdparty"))
    for name, cmd in list(COMMANDS.items()):
        if name.startswith(("workbench", "TUI")):
            COMMANDS[f"{name} (baseline)"] = ["env", f"PYTHONPATH={path}", sys.executable, "-c", BOOT, *cmd[1:]]


def main(repeats: int = 5) -> None:
    write_kernel()
    for cmd in COMMANDS.values():  # warm: compile and cache everything once
        wall(cmd)
    times = {name: [] for name in COMMANDS}
    cpu = {name: [] for name in COMMANDS}
    for _ in range(repeats):  # interleaved, so every command sees the same machine load
        for name, cmd in COMMANDS.items():
            w, c = wall(cmd)
            times[name].append(w)
            cpu[name].append(c)
    base = statistics.median(times["python -c pass"])
    numpy = statistics.median(times["import numpy"])
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; medians of {repeats}")
    print(f"{'command':40s} {'wall s':>7s} {'cpu s':>7s} {'x python':>9s} {'x numpy':>8s} {'target s':>9s}")
    for name, ts in times.items():
        med = statistics.median(ts)
        target = TARGETS.get(name.removesuffix(" (baseline)"))
        mark = "" if target is None else ("  ok" if med <= target else "  over")
        print(f"{name:40s} {med:7.3f} {statistics.median(cpu[name]):7.3f} {med / base:9.1f} {med / numpy:8.2f} "
              f"{target if target else '':>9}{mark}")


if __name__ == "__main__":
    if len(sys.argv) > 2:
        with_baseline(sys.argv[2])
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
