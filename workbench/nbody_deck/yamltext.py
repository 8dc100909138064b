"""Case YAML as text: plain nested data with a comment per key, written like the hand-written
cases (block mappings, short numeric lists in flow style, ``value unit`` strings).

The importer builds the case as nested dicts and lists whose leaves are numbers, booleans
and strings (``"4.32e7 s"``); :func:`dump` writes it with the comments it is given by key
path. :func:`number` writes a float in the shortest form that reads back to the same float.
"""

from __future__ import annotations

import json
import re

import yaml

_FLOW_ITEM = re.compile(r"^[A-Za-z0-9_.+\-/^ ]+$")  # no brackets or commas: safe in [a, b]


def number(v) -> str:
    """The shortest decimal that reads back as ``v``: plain between 1e-3 and 1e6
    (``13375``, ``0.053``), with an exponent outside (``4.32e7``, ``5.58e-6``)."""
    if isinstance(v, bool):
        raise TypeError(f"not a number: {v!r}")
    if isinstance(v, int):
        return str(v)
    v = float(v)
    if v == 0.0:
        return "0"
    if 1e-3 <= abs(v) < 1e6:
        text = repr(v)
        return text[:-2] if text.endswith(".0") else text
    for p in range(1, 18):
        text = f"{v:.{p}e}" if p > 1 else f"{v:.0e}"
        if float(text) == v:
            break
    mantissa, exp = text.split("e")
    if "." in mantissa:
        mantissa = mantissa.rstrip("0").rstrip(".")
    return f"{mantissa}e{int(exp)}"


def quantity(v, unit: str) -> str | int | float:
    """``"<number> <unit>"``, or the bare number for a dimensionless value."""
    if not unit or unit == "1":
        return v if isinstance(v, int) else float(v)
    return f"{number(v)} {unit}"


def scalar(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return _yaml_float(v)
    text = str(v)
    plain = (text and not text.startswith(("- ", "[", "{", "&", "*", "!", "|", ">", "%", "@", "`", "'", '"', "#"))
             and ": " not in text and " #" not in text and not text.endswith(":") and "\n" not in text)
    if plain and yaml.safe_load(text) == text:
        return text
    return json.dumps(text)


def _yaml_float(v: float) -> str:
    """A float as YAML 1.1 (PyYAML) reads a float: a dot in the mantissa and a signed
    exponent (``1.0e-4``, ``4.32e+7``); ``1e-4`` would read as a string."""
    text = number(v)
    if "e" in text:
        mantissa, exp = text.split("e")
        text = f"{mantissa if '.' in mantissa else mantissa + '.0'}e{int(exp):+d}"
    elif "." not in text:
        text += ".0"
    return text


def _flowable(items) -> bool:
    return all(isinstance(x, (int, float)) and not isinstance(x, bool)
               or isinstance(x, str) and _FLOW_ITEM.match(x) and scalar(x) == x for x in items)


def _key(k) -> str:
    return scalar(k)


def dump(data: dict, comments: dict | None = None) -> str:
    """YAML text of ``data``; ``comments`` maps key paths (tuples of keys and list
    indices) to a comment for that line. Top-level sections are separated by a blank line."""
    comments = comments or {}
    out: list[str] = []
    for i, (key, value) in enumerate(data.items()):
        if i and isinstance(value, (dict, list)):
            out.append("")
        _item(out, 0, _key(key), value, (key,), comments)
    return "\n".join(out) + "\n"


def _note(comments, path) -> str:
    c = comments.get(path)
    return f"  # {c}" if c else ""


def _item(out, indent, head, value, path, comments):
    pad = " " * indent
    if isinstance(value, dict):
        out.append(f"{pad}{head}:{_note(comments, path)}")
        for k, v in value.items():
            _item(out, indent + 2, _key(k), v, path + (k,), comments)
    elif isinstance(value, list):
        if _flowable(value):
            out.append(f"{pad}{head}: [{', '.join(scalar(x) for x in value)}]{_note(comments, path)}")
            return
        out.append(f"{pad}{head}:{_note(comments, path)}")
        for j, item in enumerate(value):
            _list_item(out, indent + 2, item, path + (j,), comments)
    else:
        out.append(f"{pad}{head}: {scalar(value)}{_note(comments, path)}")


def _list_item(out, indent, item, path, comments):
    pad = " " * indent
    if isinstance(item, dict):
        start = len(out)
        for k, v in item.items():
            _item(out, indent + 2, _key(k), v, path + (k,), comments)
        if start == len(out):
            out.append(f"{pad}- {{}}")
        else:
            out[start] = f"{pad}- {out[start].lstrip()}"
            note = _note(comments, path)
            if note and "  # " not in out[start]:
                out[start] += note
    elif isinstance(item, list):
        out.append(f"{pad}- [{', '.join(scalar(x) for x in item)}]{_note(comments, path)}")
    else:
        out.append(f"{pad}- {scalar(item)}{_note(comments, path)}")
