"""NBODY input decks (TN D-7543's NAMELIST input, l. 1265-1544) <-> case files.

* :func:`import_deck` / :func:`import_text`: a deck of stacked NAMELIST data sets -> case
  YAML and loaded cases, with what could not be converted as located problems
  (:mod:`~workbench.nbody_deck.importer`);
* :func:`export_case`: a case -> a deck, for the cases NBODY's input can express
  (:mod:`~workbench.nbody_deck.exporter`);
* :func:`is_deck`: tells a deck from a case file by its name or its first line.

The COMMON map is :mod:`~workbench.nbody_deck.table3` (Table III) and
:mod:`~workbench.nbody_deck.locations` (locations <-> quantity names, from the quantity
catalogue); the input variables are :mod:`~workbench.nbody_deck.variables`.
"""

from __future__ import annotations

import re
from pathlib import Path

# the importer and exporter (f90nml, the variable tables) load on first use: a case file
# that is YAML needs only is_deck
_LAZY = {"DeckExport": "exporter", "export_case": "exporter", "DeckImport": "importer",
         "ImportedCase": "importer", "import_deck": "importer", "import_text": "importer"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

DECK_SUFFIXES = (".nml", ".deck", ".nbody")
CASE_SUFFIXES = (".yaml", ".yml")
_GROUP = re.compile(r"^\s*[&$][A-Za-z]")


def is_deck(path) -> bool:
    """A deck by its suffix (.nml, .deck, .nbody); a file with another suffix than .yaml or
    .yml is a deck if its first line that is neither blank nor a comment opens a NAMELIST
    group (``&NAME`` or ``$NAME``)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in DECK_SUFFIXES:
        return True
    if suffix in CASE_SUFFIXES:
        return False
    try:
        with path.open() as fh:
            for line in fh:
                if line.strip() and not line.lstrip().startswith(("!", "#")):
                    return bool(_GROUP.match(line))
    except OSError:
        return False
    return False


__all__ = ["DeckExport", "DeckImport", "ImportedCase", "export_case", "import_deck", "import_text", "is_deck"]
