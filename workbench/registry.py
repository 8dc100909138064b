"""The plugin registry, filled from entry points, one group per kind.

Built-in plugins are registered exactly as a third-party package registers its own:

.. code-block:: toml

    [project.entry-points."workbench.integrators"]
    my-rk = "my_package.integrators:MyRK"

Listing names reads only the entry-point metadata; a plugin is imported when it is used
or described. The metadata of every installed distribution is scanned once and kept in
the workbench's cache folder (:func:`entry_points`), so a command that flies nothing does
not pay for reading it, nor for importing :mod:`importlib.metadata`. A plugin that breaks is refused with its name and the reason, never a
traceback, and skipped where plugins are listed (:meth:`Registry.problems` lists them):

* it fails to import (whatever it raises, ``SystemExit`` included);
* it is built for another plugin API: a plugin declares the version of
  :mod:`workbench.plugin` it was written for as ``plugin_api = "MAJOR.MINOR"`` (class data,
  or a module-level name beside it); a different major version, or a newer minor one, is
  refused, both versions named;
* it does not implement its kind's protocol (:func:`workbench.protocols.contract_problems`:
  a missing method or class attribute, a method that cannot take the protocol's arguments);
* two packages register the same name of one kind for different objects.
"""

from __future__ import annotations

import json
import os
import re
import sys
import warnings
from importlib import import_module
from pathlib import Path

from .errors import PluginError

#: the version of the plugin interface (:mod:`workbench.plugin`): a new minor version only adds,
#: a new major version changes or removes something a plugin may use
API_VERSION = "1.0"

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
    "exporters": "writers of results in other formats (output.export in a case)",
    "sections": "case sections declared by plugins (workbench.plugin.Section), beside an analysis mode's own",
}


def cache_root() -> Path:
    """The workbench's cache folder: $WORKBENCH_CACHE_DIR, else the user's cache folder."""
    env = os.environ.get("WORKBENCH_CACHE_DIR")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "workbench"


class CachedEntryPoint:
    """An entry point read back from the cache: what :class:`importlib.metadata.EntryPoint`
    offers the registry (``name``, ``value``, ``group``, ``module``, ``dist.name``, ``load()``)."""

    _VALUE = re.compile(r"(?P<module>[\w.]+)\s*(:\s*(?P<attr>[\w.]+)\s*)?")

    class _Dist:
        def __init__(self, name):
            self.name = name

    def __init__(self, name: str, value: str, group: str, dist: str | None):
        self.name, self.value, self.group = name, value, group
        self.dist = self._Dist(dist) if dist else None

    @property
    def module(self) -> str:
        return self._VALUE.match(self.value).group("module")

    def load(self):
        match = self._VALUE.match(self.value)
        obj = import_module(match.group("module"))
        for attr in filter(None, (match.group("attr") or "").split(".")):
            obj = getattr(obj, attr)
        return obj


def _distributions_in(folder: str) -> list:
    """[name, modification times] of each distribution's metadata folder in ``folder`` (what
    importlib.metadata reads there) and of its entry_points.txt (setuptools rewrites an
    .egg-info's files in place, which leaves the folder's time alone), sorted."""
    out = []
    with os.scandir(folder) as it:
        for e in it:
            if e.name.endswith((".dist-info", ".egg-info")):
                stamps = []
                for path in (e.path, os.path.join(e.path, "entry_points.txt")):
                    try:
                        stamps.append(os.stat(path).st_mtime_ns)
                    except OSError:
                        stamps.append(None)
                out.append([e.name, *stamps])
    return sorted(out)


def _path_mtimes() -> list:
    """What the installed distributions depend on: for each folder on sys.path, the names
    and modification times of its ``.dist-info`` and ``.egg-info`` folders (installing,
    upgrading or removing a package, editable ones included, changes them); for a zip file,
    its modification time. Other files do not count: the working directory of ``python -m
    workbench`` changes with every result written there, which must not cost a scan of every
    package's metadata."""
    out = []
    for entry in sys.path:
        folder = entry or "."
        try:
            out.append(_distributions_in(folder) if os.path.isdir(folder) else os.stat(folder).st_mtime_ns)
        except OSError:
            out.append(None)
    return out


def _scan_metadata() -> dict[str, list]:
    """{group: [[name, value, distribution], ...]} of the ``workbench.*`` groups, from the
    metadata of every installed distribution (the first of a name wins, as in importlib)."""
    from importlib.metadata import entry_points as metadata_entry_points

    groups = metadata_entry_points()
    # Python 3.11 returns SelectableGroups (a dict of groups), 3.12 one EntryPoints
    eps = [ep for grp in dict.values(groups) for ep in grp] if isinstance(groups, dict) else list(groups)
    out: dict[str, list] = {}
    for ep in eps:
        if ep.group.startswith("workbench."):
            dist = getattr(ep, "dist", None)
            out.setdefault(ep.group, []).append([ep.name, ep.value, dist.name if dist is not None else None])
    return out


_scanned: dict[str, list] | None = None


def _all_entry_points() -> dict[str, list]:
    """The scan of :func:`_scan_metadata`, from a cache file while the folders on sys.path are
    unchanged (one file per interpreter and sys.path, so that ``python -m`` and a script do not
    overwrite each other's)."""
    global _scanned
    if _scanned is None:
        import hashlib

        where = json.dumps([sys.executable, sys.version, sys.path])
        path = cache_root() / f"entry_points-{hashlib.sha1(where.encode()).hexdigest()[:16]}.json"
        mtimes = _path_mtimes()
        try:
            cached = json.loads(path.read_text())
            if cached["where"] == where and cached["mtimes"] == mtimes:
                _scanned = cached["groups"]
        except (OSError, ValueError, KeyError, TypeError):
            pass
        if _scanned is None:
            _scanned = _scan_metadata()
            try:  # a cache that cannot be written costs only the next start-up's scan
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
                tmp.write_text(json.dumps({"where": where, "mtimes": mtimes, "groups": _scanned}))
                os.replace(tmp, path)
            except OSError:
                pass
    return _scanned


def entry_points(group: str) -> list:
    """The installed entry points of one group (``workbench.forces``, ...), imports nothing."""
    return [CachedEntryPoint(name, value, group, dist) for name, value, dist in _all_entry_points().get(group, ())]


def api_problem(obj, module=None) -> str:
    """Why ``obj`` (built for ``plugin_api``) cannot run on this workbench's API, or ""."""
    wanted = getattr(obj, "plugin_api", None)
    if wanted is None and module is not None:
        wanted = getattr(module, "plugin_api", None)
    if wanted is None:
        return ""  # undeclared: taken as written for this version
    try:
        major, minor = (int(x) for x in str(wanted).split(".")[:2])
    except ValueError:
        return f"its plugin_api {wanted!r} is not a version MAJOR.MINOR (this workbench: {API_VERSION})"
    ours = tuple(int(x) for x in API_VERSION.split("."))
    if major != ours[0] or minor > ours[1]:
        return f"it is built for plugin API {wanted}, and this workbench has plugin API {API_VERSION}"
    return ""


def singular(kind: str) -> str:
    """``forces`` -> ``force``, ``ephemerides`` -> ``ephemeris`` (for messages)."""
    return "ephemeris" if kind == "ephemerides" else kind[:-1]


class Registry:
    """Plugins by kind and name."""

    def __init__(self, extra: dict[str, dict[str, type]] | None = None):
        self._eps = {kind: {} for kind in KINDS}
        self._twice: dict[tuple[str, str], list[str]] = {}  # names registered for different objects
        for kind in KINDS:
            for ep in entry_points(group=f"workbench.{kind}"):
                first = self._eps[kind].setdefault(ep.name, ep)
                if first.value != ep.value:  # the same distribution seen twice is no conflict
                    self._twice.setdefault((kind, ep.name), [_origin(first)]).append(_origin(ep))
        self._loaded: dict[tuple[str, str], type] = {}
        self._extra = bool(extra)
        for kind, plugins in (extra or {}).items():
            for name, cls in plugins.items():
                self._eps.setdefault(kind, {})[name] = None
                self._loaded[(kind, name)] = cls

    def fingerprint(self) -> str | None:
        """A digest of what validating a case depends on besides its text: the interpreter,
        the installed entry points, and the size and modification time of every source and
        data file of the workbench and of the packages that provide the plugins (an edit of
        an editable install changes it). None for a registry given plugins in code (tests):
        their classes have no files to watch."""
        if self._extra:
            return None
        import hashlib
        from importlib.util import find_spec

        tops = {"workbench"} | {ep.value.split(":")[0].split(".")[0]
                                for eps in self._eps.values() for ep in eps.values() if ep is not None}
        digest = hashlib.sha1(json.dumps([sys.executable, sys.version, sorted(
            (kind, name, ep.value) for kind, eps in self._eps.items() for name, ep in eps.items())]).encode())
        for top in sorted(tops):
            try:
                spec = find_spec(top)  # a top-level name: found, not imported
            except (ImportError, ValueError):
                spec = None
            folders = list(spec.submodule_search_locations or ()) if spec else []
            files = [spec.origin] if spec and spec.origin and not folders else []
            for folder in folders:
                for root, dirs, names in os.walk(folder):
                    dirs[:] = [d for d in dirs if d != "__pycache__"]  # bytecode and numba's cache
                    files.extend(os.path.join(root, n) for n in names)
            for f in sorted(files):
                try:
                    st = os.stat(f)
                except OSError:
                    continue
                digest.update(f"{f}\0{st.st_size}\0{st.st_mtime_ns}\n".encode())
        return digest.hexdigest()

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
        if key in self._twice:
            raise PluginError(f"{singular(kind)} plugin {name!r} is registered twice, for different objects: "
                              f"{'; '.join(self._twice[key])} (uninstall one of the packages)")
        try:
            cls = ep.load()
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - a broken third-party plugin must not stop the
            # program, not even one that calls sys.exit() at import (SystemExit is no Exception)
            raise PluginError(f"{singular(kind)} plugin {name!r} ({ep.value}) failed to load: "
                              f"{type(exc).__name__}: {exc}") from None
        self._check(kind, name, cls, ep.value, sys.modules.get(ep.module))
        self._loaded[key] = cls
        return cls

    @staticmethod
    def _check(kind, name, obj, where, module=None) -> None:
        """Refuse a plugin built for another API or one that breaks its kind's protocol."""
        from .protocols import contract_problems

        reason = api_problem(obj, module)
        if reason:
            raise PluginError(f"{singular(kind)} plugin {name!r} ({where}) is refused: {reason}")
        problems = contract_problems(kind, obj)
        if problems:
            raise PluginError(f"{singular(kind)} plugin {name!r} ({where}) does not implement the {kind} "
                              f"protocol: {'; '.join(problems)}")

    def problems(self) -> list[tuple[str, str, str]]:
        """(kind, name, reason) of every registered plugin that cannot be used (imports each)."""
        out = []
        for kind in KINDS:
            for name in self.names(kind):
                try:
                    self.get(kind, name)
                except PluginError as exc:
                    out.append((kind, name, str(exc)))
        return out

    def available(self, kind: str) -> dict[str, type]:
        """Every loadable plugin of a kind; broken ones warn and are skipped."""
        out = {}
        for name in self.names(kind):
            try:
                out[name] = self.get(kind, name)
            except PluginError as exc:
                warnings.warn(str(exc), stacklevel=2)
        return out


def _origin(ep) -> str:
    dist = getattr(ep, "dist", None)
    return f"{ep.value} (from {dist.name})" if dist is not None else ep.value


_default: Registry | None = None


def default_registry() -> Registry:
    global _default
    if _default is None:
        _default = Registry()
    return _default
