"""Plugin options declared as data: name, type, default, unit, bounds, choices, text.

The same declarations validate the ``use:`` blocks of case files, print in
``workbench plugins`` and drive the TUI forms.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .units import UnitError, parse_value

INT_LIMIT = 2**63 - 1  # the largest integer a compiled (int64) kernel argument holds

# the folder of the case file being read: a relative input file is taken from there, so a
# case finds its tables wherever it is run from (None: the working directory's)
_CASE_FOLDER: ContextVar[Path | None] = ContextVar("case_folder", default=None)


@contextmanager
def case_folder(file):
    """While a case file is read, the relative ``path`` options are its folder's."""
    token = _CASE_FOLDER.set(Path(file).parent if file else None)
    try:
        yield
    finally:
        _CASE_FOLDER.reset(token)


@dataclass(frozen=True)
class Option:
    name: str
    type: type = float  # float, int, bool, str, list (of names; ``choices`` bounds its items)
    default: Any = None
    unit: str = ""  # unit of a bare number; strings with units are converted to SI
    low: float | None = None  # bounds in SI
    high: float | None = None
    choices: tuple = ()
    description: str = ""
    required: bool = False
    plugin_kind: str = ""  # a str option naming an installed plugin of this kind (e.g. "atmospheres")
    finite: bool = True  # a float option refuses NaN and infinity unless this is False
    path: bool = False  # a str option naming an input file: relative to the case file, must exist

    def describe(self) -> str:
        parts = [self.type.__name__]
        if self.unit:
            parts.append(self.unit)
        if self.choices:
            parts.append("one of " + ", ".join(map(str, self.choices)))
        if self.plugin_kind:
            parts.append(f"an installed {self.plugin_kind} plugin")
        if self.path:
            parts.append("a file; a relative path is the case file's folder's")
        if self.low is not None or self.high is not None:
            parts.append(f"in [{self.low if self.low is not None else '-inf'}, "
                         f"{self.high if self.high is not None else 'inf'}]")
        default = "required" if self.required else f"default {self.default!r}"
        return f"{self.name} ({', '.join(parts)}; {default}): {self.description}"

    def convert(self, raw):
        """Validated value of a raw YAML value; raises ValueError with the reason."""
        if self.type is bool:
            if not isinstance(raw, bool):
                raise ValueError(f"expected true or false, got {raw!r}")
            return raw
        if self.type is list:
            # an empty list is a value (no names) unless the option is required
            if not isinstance(raw, (list, tuple)) or (self.required and not raw) \
                    or not all(isinstance(x, str) for x in raw):
                raise ValueError(f"expected a list of names, got {raw!r}")
            bad = [x for x in raw if self.choices and x not in self.choices]
            if bad:
                raise ValueError(f"unknown {', '.join(map(repr, bad))} (valid: {', '.join(self.choices)})")
            if len(set(raw)) != len(raw):
                raise ValueError(f"a name is listed twice in {raw!r}")
            return tuple(raw)
        if self.type is str:
            if not isinstance(raw, str):
                raise ValueError(f"expected text, got {raw!r}")
            if self.choices and raw not in self.choices:
                raise ValueError(f"expected one of {', '.join(self.choices)}, got {raw!r}")
            if self.plugin_kind:
                from .registry import default_registry

                names = default_registry().names(self.plugin_kind)
                if raw not in names:
                    raise ValueError(f"expected one of {', '.join(names) or 'none'} (installed "
                                     f"{self.plugin_kind} plugins), got {raw!r}")
            return input_file(raw) if self.path and raw else raw
        if self.type is int:
            if isinstance(raw, bool) or not isinstance(raw, int):
                raise ValueError(f"expected an integer, got {raw!r}")
            if abs(raw) > INT_LIMIT:  # compiled kernels take 64-bit integers
                raise ValueError(f"expected an integer of magnitude at most {INT_LIMIT}, got {raw!r}")
            value = raw
        else:
            try:
                value = parse_value(raw, self.unit, finite=self.finite)
            except UnitError as exc:
                raise ValueError(str(exc)) from None
        if self.low is not None and value < self.low:
            raise ValueError(f"expected a value >= {self.low} {self.unit}".rstrip() + f", got {raw!r}")
        if self.high is not None and value > self.high:
            raise ValueError(f"expected a value <= {self.high} {self.unit}".rstrip() + f", got {raw!r}")
        return value


def input_file(text: str) -> str:
    """The absolute path of an input file named in a case: ``~`` expanded, a relative path
    taken from the folder of the case file being read (see :func:`case_folder`); raises
    ValueError, naming the path looked at, if there is no such file."""
    path = Path(os.path.expanduser(text))
    folder = _CASE_FOLDER.get()
    if not path.is_absolute() and folder is not None:
        path = folder / path
    if not path.is_file():
        where = f" (a relative path is taken from the case file's folder, {folder or '.'})" \
            if not Path(text).is_absolute() and folder is not None else ""
        raise ValueError(f"no such file: {str(path)!r}{where}")
    return os.path.abspath(path)


def validate(options: tuple[Option, ...], raw: dict, where) -> dict:
    """Options dict from a raw mapping; ``where(key, message)`` raises the located error."""
    known = {o.name: o for o in options}
    out = {}
    for key in raw:
        if key == "use":
            continue
        if key not in known:
            allowed = ", ".join(known) or "none"
            where(key, f"unknown option {key!r} (options: {allowed})")
    for opt in options:
        if opt.name in raw:
            try:
                out[opt.name] = opt.convert(raw[opt.name])
            except ValueError as exc:
                where(opt.name, str(exc))
        elif opt.required:
            where(opt.name, f"missing required option ({opt.describe()})")
        else:
            out[opt.name] = opt.default
    return out


def parse_intervals(entries, name: str = "intervals") -> list[tuple[float, float]]:
    """A table of intervals by time, from entries ``"DT until T"`` (or a last ``"DT"``),
    with units: [(DT s, T s)], T increasing, the last one infinite. MAESTRO's print table
    (OUT1's TOUT/DTOUT) and compute-interval table (TIMEC's TCOMP/DELT); ``name`` names the
    option in messages."""
    table = []
    for k, entry in enumerate(entries, 1):
        text = str(entry).strip()
        dt_text, _, until = text.partition(" until ")
        try:
            dt = parse_value(dt_text.strip(), "s")
            end = parse_value(until.strip(), "s") if until else float("inf")
        except Exception as exc:  # noqa: BLE001 - the message names the entry
            raise ValueError(f"{name}[{k}]: expected 'DT until T' (e.g. '600 s until 1 d'), got {text!r}: {exc}") \
                from None
        if not dt > 0.0:
            raise ValueError(f"{name}[{k}]: the interval must be > 0 s, got {text!r}")
        if table and not end > table[-1][1]:
            raise ValueError(f"{name}[{k}]: the switching times must increase ({text!r})")
        if not until and k != len(entries):
            raise ValueError(f"{name}[{k}]: only the last entry may omit 'until T' ({text!r})")
        table.append((dt, end))
    if not table:
        raise ValueError(f"{name}: expected at least one entry 'DT until T'")
    return table


@dataclass(frozen=True)
class IntervalTable(Option):
    """An option holding a table of intervals by time (:func:`parse_intervals`), checked
    when the case is read; the value is the list of entries as written."""

    type: type = list

    def convert(self, raw):
        if not isinstance(raw, (list, tuple)) or not all(isinstance(x, str) for x in raw):
            raise ValueError(f"expected a list of entries 'DT until T' and a last 'DT', got {raw!r}")
        if raw:
            parse_intervals(raw, self.name)
        return tuple(raw)
