"""Only workbench.tui's app, panes and widgets import Textual: the headless core, the CLI
and the TUI's own helper modules must not. A fresh interpreter is the only way to prove
that an import really stays deferred."""

from __future__ import annotations

import json
import subprocess
import sys

HEADLESS = [
    "workbench", "workbench.cli", "workbench.runners", "workbench.case", "workbench.registry",
    "workbench.report", "workbench.quantities", "workbench.options", "workbench.engine.flight",
    "workbench.kernels", "wb_builtin.forces", "wb_builtin.integrators", "wb_builtin.solvers",
    "wb_builtin.modes",
    # the TUI's headless helpers
    "workbench.tui", "workbench.tui.store", "workbench.tui.jobs", "workbench.tui.yamledit",
    "workbench.tui.formspec", "workbench.tui.plotdata", "workbench.tui.export", "workbench.tui.templates",
]

PROBE = """
import importlib, json, sys
for name in sys.argv[1:]:
    importlib.import_module(name)
from workbench.registry import default_registry
reg = default_registry()
for kind in ("forces", "integrators", "solvers", "modes"):
    reg.available(kind)  # loading every plugin must not pull in the UI either
print(json.dumps(sorted({m.split(".")[0] for m in sys.modules} & {"textual", "textual_plotext", "matplotlib"})))
"""


def test_headless_packages_never_import_textual():
    out = subprocess.run([sys.executable, "-c", PROBE, *HEADLESS], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []


def test_the_app_does_import_textual():
    # the probe itself works: the app module does pull Textual in
    code = "import sys, workbench.tui.app; print('textual' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"
