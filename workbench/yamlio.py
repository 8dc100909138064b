"""YAML loading that keeps line marks, so errors can point at the line of a key.

The safe loader builds plain dicts, lists and scalars; a side table maps each key path
(a tuple of keys and list indices) to its 1-based line number.
"""

from __future__ import annotations

import yaml

from .errors import CaseError


class _MarkedLoader(yaml.SafeLoader):
    """SafeLoader that records the line of every mapping key and sequence item."""


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    out = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if key in out:
            raise CaseError(f"duplicate key {key!r}", line=key_node.start_mark.line + 1)
        out[key] = loader.construct_object(value_node, deep=True)
        loader._marks.append((id(out), key, key_node.start_mark.line + 1))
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


_MarkedLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_MarkedLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)


class Marks:
    """Line numbers by object identity and key, filled by :func:`load`."""

    def __init__(self, entries, objects):
        self._lines = {(oid, key): line for oid, key, line in entries}
        self._objects = objects  # keeps the ids valid

    def line(self, container, key=None) -> int | None:
        """Line of ``container[key]`` (or of the container itself when key is None)."""
        line = self._lines.get((id(container), key))
        if line is None and key is not None:
            line = self._lines.get((id(container), None))
        return line


def load(text: str, file: str | None = None):
    """Parse YAML text; returns (data, marks). Syntax errors become CaseError."""
    loader = _MarkedLoader(text)
    loader._marks = []
    loader._objects = []
    try:
        data = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise CaseError(f"YAML syntax: {exc.problem or exc}", file=file,
                        line=mark.line + 1 if mark else None) from None
    except CaseError as exc:
        raise CaseError(exc.detail, file=file, line=exc.line) from None
    finally:
        loader.dispose()
    return data, Marks(loader._marks, loader._objects)
