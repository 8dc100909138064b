"""Fixtures of the deck tests: the bundled decks, imported once for the whole test run."""

from pathlib import Path

import pytest

DECKS = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "decks"


@pytest.fixture(scope="session")
def imported():
    """name of a bundled deck -> its DeckImport."""
    from workbench.nbody_deck import import_deck

    return {p.stem: import_deck(p) for p in sorted(DECKS.glob("*.nml"))}
