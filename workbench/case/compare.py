"""A case as plain data, to compare two cases by what they say rather than how they are written.

:func:`case_data` keeps every field of a loaded :class:`~workbench.case.model.Case` (SI
values, structure, plugin uses) and leaves out where and how it was written: the file, the
name, description and reference texts, the parsed YAML and the line of each item. The
integrator is taken as its plugin reads its options (``vars`` of the plugin built from
them), so that an option left to its default and the same value written out compare
equal: ``nbody-rk4`` reads ``erlimt: None`` as 3 EREF. :func:`differences` lists the key
paths where two such data differ.
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

from .model import Case, PluginUse

WRITING = ("file", "name", "description", "reference", "raw")  # Case fields that say how it was written


def case_data(case: Case, registry=None) -> dict:
    from ..registry import default_registry

    registry = registry or default_registry()
    out = {f.name: _plain(getattr(case, f.name)) for f in dataclasses.fields(case) if f.name not in WRITING}
    use = case.integrator
    plugin = registry.get("integrators", use.name)(**dict(use.options))
    out["integrator"] = {"name": use.name, "reads": _plain(dict(vars(plugin)))}
    return out


def _plain(value):
    if isinstance(value, PluginUse):
        return {"name": value.name, "options": _plain(value.options)}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value) if f.name != "line"}
    if isinstance(value, (dict, MappingProxyType)):
        return {k: _plain(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def differences(a, b, path: str = "") -> list[str]:
    """``path: a != b`` for every leaf where two :func:`case_data` results differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            p = f"{path}.{k}" if path else str(k)
            if k not in a or k not in b:
                out.append(f"{p}: {'missing' if k not in a else a[k]!r} != {'missing' if k not in b else b[k]!r}")
            else:
                out += differences(a[k], b[k], p)
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{path}[{i}]")]
    return [] if a == b else [f"{path}: {a!r} != {b!r}"]
