"""The example third-party plugin works through the public interface, registered like
any plugin (entry point in its own pyproject.toml)."""

import tomllib
from dataclasses import replace
from pathlib import Path


from workbench.case.model import PluginUse
from workbench.registry import Registry
from workbench.runners import run

PLUGIN = Path(__file__).resolve().parents[2] / "plugins" / "example_thirdparty"


def test_entry_point_is_declared():
    meta = tomllib.loads((PLUGIN / "pyproject.toml").read_text())
    eps = meta["project"]["entry-points"]["workbench.solvers"]
    assert eps == {"levenberg-marquardt": "wb_example.levenberg:LevenbergMarquardt"}


def test_third_party_solver_solves_example1(example1, monkeypatch):
    monkeypatch.syspath_prepend(str(PLUGIN))
    from wb_example.levenberg import LevenbergMarquardt

    reg = Registry(extra={"solvers": {"levenberg-marquardt": LevenbergMarquardt}})
    assert "levenberg-marquardt" in reg.names("solvers")
    case = replace(example1, level1=replace(example1.level1, solver=PluginUse("levenberg-marquardt")))
    result = run(case, reg)
    assert result.status == "converged"
    assert abs(result.headline()["payload_ratio"] - 0.6285279) < 2e-4  # printed, l. 1748
