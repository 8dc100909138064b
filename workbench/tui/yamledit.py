"""Edits of case text that keep the analyst's comments and layout.

The YAML editor's text is the document; the form changes it by splicing the text of one
value, located by PyYAML's node marks, so the comments (NBODY names, manual lines) and
the formatting everywhere else stay as written. Where a splice cannot express an edit
(a block collection replaced whole, a key under a scalar), the data are edited and the
text is dumped again; the functions then return ``rewritten=True`` so the caller can say
that comments were dropped.

Paths are tuples of mapping keys and list indices from the document root:
``("vehicle", "stages", 0, "isp")``. Headless: no Textual here.
"""

from __future__ import annotations

import json
import re

import yaml

_RESERVED = {"", "~", "null", "Null", "NULL"}


def _reads_as(fragment: str):
    """What ``fragment`` reads as inside a flow sequence (the strictest place a value is
    spliced: ``[..., fragment, ...]``): the loaded scalar, or ``_NOT_A_SCALAR``."""
    try:
        node = yaml.compose(f"[{fragment}]", Loader=yaml.SafeLoader)
    except yaml.YAMLError:
        return _NOT_A_SCALAR
    if not isinstance(node, yaml.SequenceNode) or len(node.value) != 1 \
            or not isinstance(node.value[0], yaml.ScalarNode):
        return _NOT_A_SCALAR
    return node.value[0]


_NOT_A_SCALAR = object()


def scalar(text: str) -> str:
    """The YAML spelling of what a user typed: verbatim when it reads back as the same
    plain scalar in block and flow context alike (``30 deg``, ``-88 deg``, ``1.0e-4``,
    ``true``), else double-quoted (JSON strings are YAML), so no input can change the
    document's structure: ``-`` (a list item), ``a: b`` (a mapping), ``[1]``, ``1, 2``,
    ``x # y`` (a comment) and ``null`` all become strings."""
    text = text.strip()
    if text in _RESERVED or "\n" in text:
        return json.dumps(text)
    node = _reads_as(text)
    if node is not _NOT_A_SCALAR and node.style is None and node.value == text:
        try:
            block = yaml.compose(f"k: {text}\n", Loader=yaml.SafeLoader)
        except yaml.YAMLError:
            block = None
        if (isinstance(block, yaml.MappingNode) and len(block.value) == 1
                and isinstance(block.value[0][1], yaml.ScalarNode) and block.value[0][1].value == text):
            return text
    return json.dumps(text)


def compose(text: str):
    return yaml.compose(text, Loader=yaml.SafeLoader)


def _child(node, key):
    """(key node, value node) of ``key`` in a mapping or sequence node, or None."""
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            if isinstance(k, yaml.ScalarNode) and k.value == str(key):
                return k, v
    elif isinstance(node, yaml.SequenceNode) and isinstance(key, int) and 0 <= key < len(node.value):
        return None, node.value[key]
    return None


def _walk(root, path):
    """Nodes along ``path``: a list of (key node, value node), as far as the path exists."""
    chain = [(None, root)]
    for key in path:
        found = _child(chain[-1][1], key)
        if found is None:
            break
        chain.append(found)
    return chain


def get(text: str, path) -> object:
    """The loaded value at ``path`` (None when absent)."""
    data = yaml.safe_load(text)
    for key in path:
        try:
            data = data[key]
        except (KeyError, IndexError, TypeError):
            return None
    return data


def _lines(text):
    return text.splitlines(keepends=True)


def _offset(lines, line):
    return sum(len(x) for x in lines[:line])


def _last_line(lines, mark) -> int:
    """The last line holding content of a node that ends at ``mark``: block nodes end at
    the next token, so trailing blank and comment-only lines belong to what follows."""
    line = mark.line
    if line >= len(lines) or not lines[line][:mark.column].strip():
        line -= 1
        while line > 0 and (not lines[line].strip() or lines[line].lstrip().startswith("#")):
            line -= 1
    return line


def _is_flow(node) -> bool:
    return isinstance(node, yaml.ScalarNode) or bool(getattr(node, "flow_style", False))


class _CleanDumper(yaml.SafeDumper):
    """Block mappings, and vectors on one line as case files write them."""


def _represent_list(dumper, data):
    flow = all(not isinstance(x, (dict, list)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_CleanDumper.add_representer(list, _represent_list)


def dump(data) -> str:
    return yaml.dump(data, Dumper=_CleanDumper, sort_keys=False, allow_unicode=True,
                     default_flow_style=False, width=100)


def _rewrite(text, edit):
    """Fallback: edit the loaded data and dump it again (comments are lost)."""
    data = yaml.safe_load(text) or {}
    edit(data)
    return dump(data)


def _set_data(data, path, value):
    for key in path[:-1]:
        if isinstance(data, dict):
            nxt = data.get(key)
            if not isinstance(nxt, (dict, list)):
                nxt = data[key] = {}
            data = nxt
        else:
            data = data[key]
    if isinstance(data, list) and path[-1] == len(data):
        data.append(value)
    else:
        data[path[-1]] = value


def _nested(keys, fragment):
    """Flow text for a value under missing keys: ``{a: {b: fragment}}``."""
    for key in reversed(keys):
        fragment = f"{{{key}: {fragment}}}"
    return fragment


def set_value(text: str, path, fragment: str, wrap_key: str | None = None) -> tuple[str, bool]:
    """Set the value at ``path`` to the YAML ``fragment`` (a scalar or flow collection).

    Missing keys are added to the nearest existing mapping. ``wrap_key``: when the
    parent of the last key is a scalar (``r: 7e11 m``), it becomes a flow mapping with
    the old scalar under ``wrap_key`` (``r: {target: 7e11 m, weight: 1 m}``).
    Returns (new text, rewritten).
    """
    path = tuple(path)
    root = compose(text)
    if root is None:
        return _rewrite(text, lambda d: _set_data(d, path, yaml.safe_load(fragment))), True
    chain = _walk(root, path)
    found = len(chain) - 1
    key_node, node = chain[-1]
    lines = _lines(text)
    if found == len(path):
        if node.tag.endswith(":null") and node.start_mark.index == node.end_mark.index and key_node:
            at = key_node.end_mark.index + 1  # "key:" with no value: write after the colon
            return text[:at] + " " + fragment + text[at:], False
        if _is_flow(node):
            return text[:node.start_mark.index] + fragment + text[node.end_mark.index:], False
        return _rewrite(text, lambda d: _set_data(d, path, yaml.safe_load(fragment))), True
    rest = path[found:]
    if isinstance(node, yaml.ScalarNode) and wrap_key and len(rest) == 1 and found == len(path) - 1:
        old = text[node.start_mark.index:node.end_mark.index]
        new = f"{{{wrap_key}: {old}, {rest[0]}: {fragment}}}"
        return text[:node.start_mark.index] + new + text[node.end_mark.index:], False
    if isinstance(node, yaml.MappingNode) and not isinstance(rest[0], int):
        value = _nested(rest[1:], fragment)
        if node.flow_style:
            close = node.end_mark.index - 1  # the "}"
            sep = ", " if node.value else ""
            return text[:close] + f"{sep}{rest[0]}: {value}" + text[close:], False
        if node.value:
            indent = node.value[0][0].start_mark.column
            after = _last_line(lines, node.value[-1][1].end_mark) + 1
            new_line = " " * indent + f"{rest[0]}: {value}\n"
            if after > 0 and after <= len(lines) and not lines[after - 1].endswith("\n"):
                new_line = "\n" + new_line
            return "".join(lines[:after]) + new_line + "".join(lines[after:]), False
    if isinstance(node, yaml.SequenceNode) and rest[0] == len(node.value) and len(rest) == 1:
        return append_item(text, path[:found], fragment)
    return _rewrite(text, lambda d: _set_data(d, path, yaml.safe_load(fragment))), True


def append_item(text: str, seq_path, fragment: str) -> tuple[str, bool]:
    """Append the flow ``fragment`` to the sequence at ``seq_path``."""
    root = compose(text)
    chain = _walk(root, tuple(seq_path))
    node = chain[-1][1]
    if len(chain) - 1 != len(seq_path) or not isinstance(node, yaml.SequenceNode):
        return _rewrite(text, lambda d: _set_data(d, tuple(seq_path), [yaml.safe_load(fragment)])), True
    if node.flow_style:
        close = node.end_mark.index - 1
        sep = ", " if node.value else ""
        return text[:close] + sep + fragment + text[close:], False
    lines = _lines(text)
    after = _last_line(lines, node.value[-1].end_mark) + 1
    return ("".join(lines[:after]) + " " * node.start_mark.column + "- " + fragment + "\n"
            + "".join(lines[after:])), False


def delete(text: str, path) -> tuple[str, bool]:
    """Remove the key or list item at ``path``. Returns (new text, rewritten)."""
    path = tuple(path)
    root = compose(text)
    chain = _walk(root, path) if root is not None else []
    if len(chain) - 1 != len(path):
        return text, False  # nothing to delete
    parent = chain[-2][1]
    key_node, node = chain[-1]
    start = key_node.start_mark if key_node is not None else node.start_mark
    if parent.flow_style:
        s, e = start.index, node.end_mark.index
        m = re.match(r"\s*,\s*", text[e:])
        if m:
            e += m.end()
        else:
            m = re.search(r",\s*$", text[:s])
            if m:
                s = m.start()
        return text[:s] + text[e:], False
    lines = _lines(text)
    first, last = start.line, _last_line(lines, node.end_mark)
    col = start.column if key_node is not None else parent.start_mark.column
    lead = lines[first][:col]
    if isinstance(parent, yaml.SequenceNode):
        lead = lines[first][:parent.start_mark.column]
    if lead.strip():
        # the first key of a list item ("- duration: ..."): keep the dash, splice up to
        # the next key so it moves up onto the dash's line
        keys = [k for k, _ in parent.value] if isinstance(parent, yaml.MappingNode) else []
        if key_node is not None and len(keys) > 1 and keys[0] is key_node:
            return text[:start.index] + text[keys[1].start_mark.index:], False
        return _rewrite(text, lambda d: _del_data(d, path)), True
    return "".join(lines[:first]) + "".join(lines[last + 1:]), False


def _del_data(data, path):
    for key in path[:-1]:
        data = data[key]
    del data[path[-1]]


def duplicate_item(text: str, seq_path, index: int) -> tuple[str, bool]:
    """Append a copy of item ``index`` of a block sequence (a stage, with its comments)."""
    root = compose(text)
    chain = _walk(root, tuple(seq_path))
    node = chain[-1][1]
    if len(chain) - 1 != len(seq_path) or not isinstance(node, yaml.SequenceNode) or node.flow_style:
        def edit(d):
            seq = d
            for key in seq_path:
                seq = seq[key]
            seq.append(json.loads(json.dumps(seq[index])))
        return _rewrite(text, edit), True
    lines = _lines(text)
    item = node.value[index]
    first = item.start_mark.line
    last = _last_line(lines, item.end_mark)
    block = lines[first:last + 1]
    if block and not block[-1].endswith("\n"):
        block[-1] += "\n"
    after = _last_line(lines, node.value[-1].end_mark) + 1
    if after > 0 and not lines[after - 1].endswith("\n"):
        lines[after - 1] += "\n"
    return "".join(lines[:after]) + "".join(block) + "".join(lines[after:]), False


def clean(text: str) -> str:
    """Text as saved: no trailing blanks, one final newline."""
    return "\n".join(line.rstrip() for line in text.splitlines()).rstrip("\n") + "\n"


class UnsafeEdit(ValueError):
    """A form value that could not be written without changing the document's structure."""


def _plain(data):
    """A deep copy as plain JSON-like data (dates as text), for comparisons."""
    return json.loads(json.dumps(data, default=str))


def _without(data, path, wrap_key=None):
    """``data`` with the value at ``path`` removed; a scalar parent (which a weight field
    wraps as ``{wrap_key: old}``) is replaced by that wrapping first."""
    data = _plain(data)
    parent = data
    for i, key in enumerate(path[:-1]):
        try:
            child = parent[key]
        except (KeyError, IndexError, TypeError):
            return data  # the path is new: nothing to remove
        if wrap_key and i == len(path) - 2 and not isinstance(child, (dict, list)):
            parent[key] = {wrap_key: child}
            return data
        parent = child
    try:
        del parent[path[-1]]
    except (KeyError, IndexError, TypeError):
        pass
    return data


def set_scalar(text: str, path, raw: str, wrap_key: str | None = None) -> tuple[str, bool]:
    """Write what a user typed into a form field as one scalar at ``path``.

    The value is spelled by :func:`scalar` and spliced by :func:`set_value`; the result
    is then read back: it must hold the value the fragment reads as at ``path`` and
    everything else as before, else the value is written double-quoted, and if even that
    does not read back, :class:`UnsafeEdit` is raised and nothing is written. So a field
    can never turn a value into a list, a mapping or a comment, whatever is typed.
    Returns (new text, rewritten) like :func:`set_value`.
    """
    path = tuple(path)
    try:
        before = yaml.safe_load(text)
    except yaml.YAMLError:
        before = None  # an unparsable document: no structure to keep
    for fragment in dict.fromkeys((scalar(raw), json.dumps(raw.strip()))):
        value = yaml.safe_load(f"[{fragment}]")[0]
        new, rewritten = set_value(text, path, fragment, wrap_key)
        try:
            after = yaml.safe_load(new)
        except yaml.YAMLError:
            continue
        if _plain(get(new, path)) != _plain(value):
            continue
        if isinstance(before, (dict, list)) and _without(after, path) != _without(before, path, wrap_key):
            continue
        return new, rewritten
    raise UnsafeEdit(f"cannot write {raw!r} as one value at {'.'.join(map(str, path))}")


def set_field_text(text: str, path, raw: str, wrap_key: str | None = None) -> tuple[str, bool]:
    """What a form field does with the text typed into it: blank removes a mapping key
    (the loader's default applies), anything else is written by :func:`set_scalar`. A
    blank list item is refused (:class:`UnsafeEdit`): removing it would shift the other
    components of a vector into its place."""
    path = tuple(path)
    if raw.strip():
        return set_scalar(text, path, raw, wrap_key)
    if path and isinstance(path[-1], int):
        raise UnsafeEdit("a component of a list cannot be left blank (type 0 for zero)")
    return delete(text, path)
