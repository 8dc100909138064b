"""The plugin registry, filled from entry points, one group per kind.

Built-in plugins are registered exactly as a third-party package registers its own:

.. code-block:: toml

    [project.entry-points."workbench.integrators"]
    my-rk = "my_package.integrators:MyRK"

Listing names reads only the entry-point metadata; a plugin is imported when it is used
or described. A plugin that fails to import (whatever it raises, ``SystemExit`` included)
is reported as broken, and skipped where plugins are listed.
"""

from __future__ import annotations

import warnings
from importlib.metadata import entry_points

from .errors import PluginError

KINDS = {
    "forces": "force terms with their compiled kernels (gravity, perturbations, aerodynamics)",
    "controls": "control laws: steering and engine switching (primer, specified angles, ...)",
    "propulsion": "propulsion models: thrust and flow rate (constant or solar power, chemical)",
    "formulations": "formulations of the equations of motion (Cowell)",
    "integrators": "trajectory integrators",
    "solvers": "level-1 boundary-value solvers",
    "optimizers": "level-2 parameter optimizers",
    "modes": "analysis modes (runners: trajectory, level 1, ...)",
    "atmospheres": "atmosphere models: a compiled service for the aerodynamics force, and a Python state",
    "ephemerides": "ephemerides of the solar-system bodies, evaluated in compiled code (NBODY's mean elements, JPL DE)",
}


def singular(kind: str) -> str:
    """``forces`` -> ``force``, ``ephemerides`` -> ``ephemeris`` (for messages)."""
    return "ephemeris" if kind == "ephemerides" else kind[:-1]


class Registry:
    """Plugins by kind and name."""

    def __init__(self, extra: dict[str, dict[str, type]] | None = None):
        self._eps = {kind: {} for kind in KINDS}
        for kind in KINDS:
            for ep in entry_points(group=f"workbench.{kind}"):
                self._eps[kind].setdefault(ep.name, ep)
        self._loaded: dict[tuple[str, str], type] = {}
        for kind, plugins in (extra or {}).items():
            for name, cls in plugins.items():
                self._eps.setdefault(kind, {})[name] = None
                self._loaded[(kind, name)] = cls

    def names(self, kind: str) -> list[str]:
        """Installed names of one kind (imports nothing)."""
        return sorted(self._eps.get(kind, {}))

    def get(self, kind: str, name: str) -> type:
        """The plugin class; an unknown name lists the installed ones."""
        if kind not in self._eps:
            raise PluginError(f"unknown plugin kind {kind!r} (kinds: {', '.join(KINDS)})")
        if not isinstance(name, str):
            raise PluginError(f"expected a {singular(kind)} plugin name, got {name!r}")
        key = (kind, name)
        if key in self._loaded:
            return self._loaded[key]
        ep = self._eps[kind].get(name)
        if ep is None:
            installed = ", ".join(self.names(kind)) or "none"
            raise PluginError(f"unknown {singular(kind)} plugin {name!r} (installed: {installed})")
        try:
            cls = ep.load()
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - a broken third-party plugin must not stop the
            # program, not even one that calls sys.exit() at import (SystemExit is no Exception)
            raise PluginError(f"{singular(kind)} plugin {name!r} ({ep.value}) failed to load: "
                              f"{type(exc).__name__}: {exc}") from None
        self._loaded[key] = cls
        return cls

    def available(self, kind: str) -> dict[str, type]:
        """Every loadable plugin of a kind; broken ones warn and are skipped."""
        out = {}
        for name in self.names(kind):
            try:
                out[name] = self.get(kind, name)
            except PluginError as exc:
                warnings.warn(str(exc), stacklevel=2)
        return out


_default: Registry | None = None


def default_registry() -> Registry:
    global _default
    if _default is None:
        _default = Registry()
    return _default
