"""The plugin registry over entry points."""

import sys
import warnings
from importlib.metadata import EntryPoint

import pytest

from workbench.errors import PluginError
from workbench.registry import Registry
from workbench.options import Option, validate


def test_builtins_are_registered_through_entry_points():
    reg = Registry()
    assert "point-mass" in reg.names("forces")
    assert {"nbody-rk4", "dop853"} <= set(reg.names("integrators"))
    assert {"nbody-hybrid", "scipy-root"} <= set(reg.names("solvers"))
    assert {"trajectory", "level1"} <= set(reg.names("modes"))


def test_unknown_name_lists_installed_ones():
    with pytest.raises(PluginError) as exc:
        Registry().get("integrators", "rk45")
    assert str(exc.value).startswith("unknown integrator plugin 'rk45' (installed: dop853, dp87, maestro-rk7, maestro-twelve, nbody-rk4")


def test_listing_does_not_import_and_broken_plugin_is_skipped():
    reg = Registry()
    reg._eps["forces"]["broken"] = EntryPoint("broken", "no_such_module_xyz:Force", "workbench.forces")
    assert "broken" in reg.names("forces")
    assert "no_such_module_xyz" not in sys.modules
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ok = reg.available("forces")
    assert "broken" not in ok and "point-mass" in ok
    assert any("broken" in str(w.message) and "failed to load" in str(w.message) for w in caught)


def test_options_validate_as_declared():
    opts = (Option("eref", float, 1e-4, low=1e-14, high=0.1), Option("method", str, "hybr", choices=("hybr", "lm")))
    errors = []

    def where(key, msg):
        errors.append((key, msg))
        raise ValueError(msg)

    assert validate(opts, {"eref": "1e-6"}, where) == {"eref": 1e-6, "method": "hybr"}
    with pytest.raises(ValueError):
        validate(opts, {"method": "newton"}, where)
    assert errors[-1] == ("method", "expected one of hybr, lm, got 'newton'")
    with pytest.raises(ValueError):
        validate(opts, {"erefs": 1}, where)
    assert errors[-1] == ("erefs", "unknown option 'erefs' (options: eref, method)")


def test_the_entry_point_scan_is_cached_until_a_folder_on_sys_path_changes(tmp_path, monkeypatch):
    """The metadata of the installed distributions is read once; the cache file stands in
    for it until installing, upgrading or removing a package changes the metadata folders
    in a folder on sys.path."""
    import json
    import os

    import workbench.registry as R

    site = tmp_path / "site"
    site.mkdir()
    monkeypatch.setattr(sys, "path", [*sys.path, str(site)])
    monkeypatch.setenv("WORKBENCH_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(R, "_scanned", None)
    real = [ep.value for ep in R.entry_points("workbench.forces")]
    assert "wb_builtin.forces.point_mass:PointMass" in real
    [cache] = (tmp_path / "cache").glob("entry_points-*.json")
    data = json.loads(cache.read_text())
    data["groups"]["workbench.forces"] = [["marker", "marker_module:Marker", "marker-dist"]]
    cache.write_text(json.dumps(data))
    monkeypatch.setattr(R, "_scanned", None)
    [marker] = R.entry_points("workbench.forces")  # read from the file, not from the metadata
    assert (marker.name, marker.module, marker.dist.name) == ("marker", "marker_module", "marker-dist")
    # a file written in a folder on sys.path (the working directory of ``python -m
    # workbench``) is no installation: the cache stands
    (site / "results.json").write_text("{}")
    stat = site.stat()
    os.utime(site, ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    monkeypatch.setattr(R, "_scanned", None)
    assert [ep.name for ep in R.entry_points("workbench.forces")] == ["marker"]
    (site / "some_package-1.0.dist-info").mkdir()  # as an installation would
    monkeypatch.setattr(R, "_scanned", None)
    assert [ep.value for ep in R.entry_points("workbench.forces")] == real


def test_an_egg_info_rewritten_in_place_invalidates_the_entry_point_cache(tmp_path, monkeypatch):
    """setuptools rewrites an .egg-info's entry_points.txt in place (its folder's time stays):
    the file's own time counts."""
    import json
    import os

    import workbench.registry as R

    site = tmp_path / "site"
    egg = site / "other.egg-info"
    egg.mkdir(parents=True)
    (egg / "entry_points.txt").write_text("")
    monkeypatch.setattr(sys, "path", [*sys.path, str(site)])
    monkeypatch.setenv("WORKBENCH_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(R, "_scanned", None)
    real = [ep.value for ep in R.entry_points("workbench.forces")]
    [cache] = (tmp_path / "cache").glob("entry_points-*.json")
    data = json.loads(cache.read_text())
    data["groups"]["workbench.forces"] = [["marker", "marker_module:Marker", "marker-dist"]]
    cache.write_text(json.dumps(data))
    monkeypatch.setattr(R, "_scanned", None)
    assert [ep.name for ep in R.entry_points("workbench.forces")] == ["marker"]
    stat = (egg / "entry_points.txt").stat()
    os.utime(egg / "entry_points.txt", ns=(stat.st_atime_ns, stat.st_mtime_ns + 10**9))
    monkeypatch.setattr(R, "_scanned", None)
    assert [ep.value for ep in R.entry_points("workbench.forces")] == real
