"""Shared fixtures: the bundled cases and a helper to build cases from text."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


@pytest.fixture(scope="session")
def example1_path():
    return CASES / "nbody" / "example1_jupiter_rendezvous_start.yaml"


@pytest.fixture(scope="session")
def example1(example1_path):
    from workbench.case import load_case

    return load_case(example1_path)
