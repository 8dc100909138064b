"""Changing a case by quantity name: ``case.with_values({"stage[1].isp": "3100 s"})``.

A value is what a case file would hold: a number in the quantity's documented unit
(``workbench quantities``; degrees for angles) or a string ``"<number> <unit>"``. Each name
is written into the case's own YAML data at the key that holds it (``stage[1].isp`` is
``vehicle.stages[1].isp``, ``costate.lambda_v.x`` the first item of ``costates.lambda_v``,
``target.r`` the target of ``level1.match.r``, ``forces.<plugin>.<option>`` the option of
that ``model.forces`` entry, ...), and the whole case is validated again by the loader: a
bad value gets the loader's own message (``file: vehicle.stages[1].isp: expected a value >
0 s, got -5``), naming the quantity it was set for. An input that no key holds (one the
loader derives, such as a plugin's resolved option) is set directly, after the same unit
check the loader makes.
"""

from __future__ import annotations

import re
from dataclasses import fields, is_dataclass, replace
from types import MappingProxyType
from typing import Mapping

import yaml

from .. import quantities as Q
from ..errors import CaseError, WorkbenchError
from ..units import UnitError, parse_value

_AXES = "xyz"
_COSTATE_SET = ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0")


def with_values(case, values: Mapping[str, object], registry=None):
    """A copy of ``case`` with the quantities of ``values`` changed (see the module text)."""
    from .loader import loads_case

    if case.raw is None:
        raise WorkbenchError(f"{case.file or case.name}: this case has no YAML data to change "
                             "(build it with load_case)")
    data = _thaw(case.raw)
    base = _reload(data, case, registry, loads_case, None)
    # inputs changed in code since the case was read (Case.with_inputs) are kept
    drift = {k: v for k, v in case.inputs.items() if base.inputs.get(k) != v}
    direct: dict[str, tuple[object, str]] = {}
    for given, raw in values.items():
        name = Q.canonical(str(given))
        try:
            q = Q.get(name, registry)
        except KeyError:
            raise CaseError(f"unknown quantity {given!r} (`workbench quantities` lists them; inputs of this "
                            f"case: {', '.join(case.inputs)})", file=case.file, key=str(given)) from None
        if not _place(data, q.name, raw):
            direct[q.name] = (raw, str(given))
        drift.pop(q.name, None)
    new = _reload(data, case, registry, loads_case, values)
    inputs = dict(new.inputs)
    inputs.update(drift)
    for name, (raw, given) in direct.items():
        if name not in inputs:
            raise CaseError(f"{given!r} is not an input of this case (inputs: {', '.join(inputs)})",
                            file=case.file, key=given)
        try:
            inputs[name] = parse_value(raw, Q.get(name).unit)
        except UnitError as exc:
            raise CaseError(str(exc), file=case.file, key=given) from None
    return replace(_keep_lines(new, case), inputs=MappingProxyType(inputs))


def _keep_lines(new, old):
    """``new`` with the ``line`` of every part (events, matches, level-2 variables, the sweep)
    taken from the same part of ``old``: the lines of the case file, not of the regenerated
    text (messages at run time name them)."""
    if is_dataclass(new) and type(new) is type(old):
        changes = {}
        for f in fields(new):
            a, b = getattr(new, f.name), getattr(old, f.name)
            kept = b if f.name == "line" else _keep_lines(a, b)
            if kept is not a:
                changes[f.name] = kept
        return replace(new, **changes) if changes else new
    if isinstance(new, tuple) and isinstance(old, tuple) and len(new) == len(old):
        kept = tuple(_keep_lines(a, b) for a, b in zip(new, old))
        return kept if any(k is not a for k, a in zip(kept, new)) else new
    return new


def _reload(data, case, registry, loads_case, values):
    """The case validated again from its (changed) YAML data; an error names the file and
    key (its line is that of the regenerated text, so it is left out) and the values set."""
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    try:
        return loads_case(text, case.file, registry)
    except CaseError as exc:
        where = f" (with_values {dict(values)!r})" if values else ""
        raise CaseError(f"{exc.detail}{where}", file=case.file, key=exc.key) from None


def _thaw(obj):
    """Plain, mutable dicts and lists of the case's YAML data."""
    if isinstance(obj, Mapping):
        return {k: _thaw(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_thaw(v) for v in obj]
    return obj


def _place(data: dict, name: str, raw) -> bool:
    """Write ``raw`` at the YAML key that holds quantity ``name``; False if no key does."""
    m = re.fullmatch(r"stage\[(\d+)\]\.(\w+)", name)
    if m:
        stages = data.get("vehicle", {}).get("stages")
        i, key = int(m.group(1)) - 1, m.group(2)
        if not isinstance(stages, list) or not 0 <= i < len(stages) or not isinstance(stages[i], dict):
            return False
        if key == "duration":
            stages[i].pop("end_time", None)  # a flight time given as NBODY's cumulative TB < 0
        stages[i][key] = raw
        return True
    m = re.fullmatch(r"initial\.(v?)([xyz])", name)
    if m:
        return _item(data.get("initial_state"), "velocity" if m.group(1) else "position", _AXES.index(m.group(2)), raw)
    m = re.fullmatch(r"costate\.lambda_([vr])\.([xyz])", name)
    if m:
        return _item(_section(data, "costates"), f"lambda_{m.group(1)}", _AXES.index(m.group(2)), raw)
    if name == "costate.lambda_m" or name in _COSTATE_SET:
        return _key(_section(data, "costates"), name.split(".")[-1], raw)
    for prefix, section in (("elements.", "elements"), ("earth_fixed.", "earth_fixed"), ("departure.", "ephemeris")):
        if name.startswith(prefix):
            init = data.get("initial_state")
            return isinstance(init, dict) and _key(init.get(section), name[len(prefix):], raw)
    if name == "epoch":
        data["epoch"] = raw
        return True
    m = re.fullmatch(r"forces\.([\w-]+)(?:\[(\d+)\])?\.(\w+)", name)
    if m:
        forces = data.get("model", {}).get("forces")
        if not isinstance(forces, list):
            return False
        same = [f for f in forces if isinstance(f, dict) and f.get("use") == m.group(1)]
        k = int(m.group(2) or 1) - 1
        return 0 <= k < len(same) and _key(same[k], m.group(3), raw)
    if name.startswith(Q.TARGET_PREFIX):
        match = data.get("level1", {}).get("match")
        key = name[len(Q.TARGET_PREFIX):]
        if not isinstance(match, dict) or key not in match:
            return False
        if isinstance(match[key], dict):
            match[key]["target"] = raw
        else:
            match[key] = raw
        return True
    return False


def _section(data: dict, key: str):
    value = data.get(key)
    return value if isinstance(value, dict) else None


def _key(mapping, key: str, raw) -> bool:
    if not isinstance(mapping, dict):
        return False
    mapping[key] = raw
    return True


def _item(mapping, key: str, k: int, raw) -> bool:
    if not isinstance(mapping, dict) or not isinstance(mapping.get(key), list):
        return False
    vec = mapping[key]
    while len(vec) <= k:
        vec.append(0.0)
    vec[k] = raw
    return True
