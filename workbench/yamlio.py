"""YAML loading that keeps line marks, so errors can point at the line of a key.

The safe loader builds plain dicts, lists and scalars; a side table maps each key path
(a tuple of keys and list indices) to its 1-based line number.

Every malformed text ends in a :class:`~workbench.errors.CaseError` with a line, within
bounded time and memory: characters YAML does not allow (control characters), keys that
are lists or mappings, numbers too long to read, nesting deeper than :data:`MAX_DEPTH`
levels, and aliases whose expansion would exceed :data:`MAX_EXPANDED_NODES` nodes (the
"billion laughs": a few lines of anchors that expand to 10^9 strings when printed or
copied) are refused while the text is composed, before anything is built from it.
"""

from __future__ import annotations

import yaml

from .errors import CaseError

# A case nests five or six levels (level1 > match > gamma > target); 64 leaves room for any
# honest file and keeps PyYAML's recursive composer and constructor far from Python's
# recursion limit (three frames per level).
MAX_DEPTH = 64
# Nodes after expanding every alias. The bundled cases have a few hundred; a grid of
# thousands of values stays far below. Each alias adds the size of what it points to, so
# an alias bomb is refused after composing a few hundred nodes, in milliseconds.
MAX_EXPANDED_NODES = 100_000
# Digits of an integer scalar: anything longer is beyond a float (1.8e308) anyway, and
# Python refuses to convert more than 4300 digits.
MAX_INT_DIGITS = 400


def _line(mark) -> int | None:
    return mark.line + 1 if mark is not None else None


class _Marking:
    """Records the line of every mapping key and sequence item (the constructors below)."""

    def __init__(self, stream):
        super().__init__(stream)
        self._marks = []
        self._objects = []

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep)
        except (CaseError, yaml.YAMLError):
            raise
        except (ValueError, OverflowError, TypeError, RecursionError) as exc:
            # a scalar the YAML types cannot hold (e.g. a date like 2024-02-30)
            raise CaseError(f"cannot read the value {_brief(node)}: {exc}", line=_line(node.start_mark)) from None


class _MarkedLoader(_Marking, yaml.SafeLoader):
    """SafeLoader that records the line of every mapping key and sequence item, and
    refuses deep nesting and alias expansion beyond the limits while composing."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = 0
        self._expanded = 0  # nodes composed so far, aliases counted by what they expand to
        self._sizes: dict[int, int] = {}  # id(node) -> expanded size of the node's subtree
        self._aliased = False  # an alias has been expanded

    def _count(self, n: int, mark, alias: bool = False) -> None:
        self._expanded += n
        self._aliased = self._aliased or alias
        if self._expanded > MAX_EXPANDED_NODES:
            if self._aliased:
                raise CaseError(f"the aliases expand to more than {MAX_EXPANDED_NODES} values (an alias bomb?); "
                                "write the values out or use fewer aliases", line=_line(mark))
            raise CaseError(f"more than {MAX_EXPANDED_NODES} values: too many for a case file", line=_line(mark))

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            node = super().compose_node(parent, index)
            # an alias to a node still being composed is recursive: the constructor refuses it
            self._count(self._sizes.get(id(node), 1), mark, alias=True)
            return node
        mark = self.peek_event().start_mark
        if self._depth >= MAX_DEPTH:
            raise CaseError(f"nesting deeper than {MAX_DEPTH} levels", line=_line(mark))
        start = self._expanded
        self._depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        self._count(1, mark)
        self._sizes[id(node)] = self._expanded - start
        return node


# libyaml's parser (PyYAML built with it), with the same constructors: about ten times
# faster than the pure-Python composer, which matters where many files are read (the
# TUI's case browser) and at every keystroke of the form. It cannot check the limits while
# composing, so it reads only texts that cannot reach them (see _fast_enough), and any error
# is read again by _MarkedLoader, whose message and line are the ones reported.
_FastLoader = type("_FastLoader", (_Marking, yaml.CSafeLoader), {}) if hasattr(yaml, "CSafeLoader") else None


def _brief(node) -> str:
    """The scalar text of a node, shortened for a message."""
    if not isinstance(node, yaml.ScalarNode):
        return "(a collection)"
    text = node.value
    return repr(text if len(text) <= 40 else text[:37] + "...")


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    out = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        if isinstance(key, (list, dict, set)):
            kind = {list: "a list", dict: "a mapping", set: "a set"}[type(key)]
            raise CaseError(f"a key must be a name, got {kind}", line=line)
        try:
            hash(key)
        except TypeError:
            raise CaseError(f"a key must be a name, got {type(key).__name__}", line=line) from None
        if key in out:
            raise CaseError(f"duplicate key {key!r}", line=line)
        out[key] = loader.construct_object(value_node, deep=True)
        loader._marks.append((id(out), key, line))
    loader._marks.append((id(out), None, node.start_mark.line + 1))
    loader._objects.append(out)
    return out


def _construct_sequence(loader, node, deep=False):
    out = [loader.construct_object(child, deep=True) for child in node.value]
    for i, child in enumerate(node.value):
        loader._marks.append((id(out), i, child.start_mark.line + 1))
    loader._marks.append((id(out), None, node.start_mark.line + 1))
    loader._objects.append(out)
    return out


def _construct_int(loader, node):
    digits = sum(ch.isdigit() for ch in str(node.value))
    if digits > MAX_INT_DIGITS:
        raise CaseError(f"a number of {digits} digits is out of range", line=_line(node.start_mark))
    return yaml.SafeLoader.construct_yaml_int(loader, node)


for _loader in filter(None, (_MarkedLoader, _FastLoader)):
    _loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
    _loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)
    _loader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def _fast_enough(text: str) -> bool:
    """Whether ``text`` cannot reach the limits, so that libyaml may read it: no anchors or
    aliases (``&``, ``*``), fewer characters than MAX_EXPANDED_NODES (a node takes at least
    one), and a bound on the nesting under MAX_DEPTH. A level of nesting is opened by a
    bracket, by an indicator (``-``, ``?``, ``:``) or by a deeper indentation, so the
    brackets of the whole text plus, on the worst line, its indentation and indicators bound
    the depth from above."""
    if _FastLoader is None or len(text) >= MAX_EXPANDED_NODES or "&" in text or "*" in text:
        return False
    brackets = text.count("[") + text.count("{")
    if brackets >= MAX_DEPTH:
        return False
    worst = 0
    for line in text.splitlines():
        body = line.lstrip(" ")
        worst = max(worst, len(line) - len(body) + body.count("-") + body.count(":") + body.count("?"))
    return worst + brackets + 2 < MAX_DEPTH


class Marks:
    """Line numbers by object identity and key, filled by :func:`load`."""

    def __init__(self, entries, objects):
        self._lines = {(oid, key): line for oid, key, line in entries}
        self._objects = objects  # keeps the ids valid

    def line(self, container, key=None) -> int | None:
        """Line of ``container[key]`` (or of the container itself when key is None)."""
        try:
            line = self._lines.get((id(container), key))
        except TypeError:  # an unhashable key asked for: the container's own line
            line = None
        if line is None and key is not None:
            line = self._lines.get((id(container), None))
        return line


def _reader_error(exc: yaml.reader.ReaderError, text: str) -> CaseError:
    """A character YAML does not allow, located by line and column."""
    before = text[:exc.position]
    line = before.count("\n") + 1
    column = exc.position - (before.rfind("\n") + 1) + 1
    char = exc.character
    code = f"#x{char:04x}" if isinstance(char, int) else repr(char)
    return CaseError(f"YAML: character {code} at column {column} is not allowed ({exc.reason}); "
                     "control characters must be written as escapes in double quotes", line=line)


def load(text: str, file: str | None = None):
    """Parse YAML text; returns (data, marks). Every malformed text becomes a CaseError."""
    if _fast_enough(text):
        loader = _FastLoader(text)
        try:
            data = loader.get_single_data()
            return data, Marks(loader._marks, loader._objects)
        except Exception:  # noqa: BLE001 - read again below, for the message and the line
            pass
        finally:
            loader.dispose()
    loader = None
    try:
        loader = _MarkedLoader(text)  # the reader checks every character here
        data = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise CaseError(f"YAML syntax: {exc.problem or exc}", file=file, line=_line(mark)) from None
    except yaml.reader.ReaderError as exc:
        err = _reader_error(exc, text)
        raise CaseError(err.detail, file=file, line=err.line) from None
    except CaseError as exc:
        raise CaseError(exc.detail, file=file, line=exc.line) from None
    except RecursionError:  # a deeper stack than MAX_DEPTH allows for (should not happen)
        raise CaseError(f"nesting too deep to read (at most {MAX_DEPTH} levels)", file=file) from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, Marks(loader._marks, loader._objects)
