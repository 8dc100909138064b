"""Paths of the bundled cases, imported by test modules (``from paths import CASES``).

Kept out of the conftest files: two of them (``tests/`` and ``tests/runners/``) are both
importable as ``conftest``, and which one a ``from conftest import ...`` finds depends on
the order pytest collected them in.
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
NBODY_CASES = CASES / "nbody"
