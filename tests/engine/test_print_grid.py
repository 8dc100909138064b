"""The printout grid (DELMAX, l. 1466): a record at every multiple of the interval, also where
a step lands on a print time itself (there the integrators once cut a vanishing step and
failed the flight: Example 1 with a 5-day interval, its first step being TB/100 = 5 days, on
NBODY's RK4; the RK8(7) cases cover the same grid on the other loop)."""

import re
from pathlib import Path

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.kernels.layout import REC_PRINT

START = Path(__file__).resolve().parents[2] / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
DAY = 86400.0


def _case(interval_days: float, integrator: str | None = None):
    text = START.read_text().replace("  steps: 100 ", f"  interval: {interval_days} d ")
    if integrator:
        text = re.sub(r"  integrator:\n(    .*\n)+", f"  integrator: {integrator}\n", text)
        text = text.replace("      coast: true ", "      step: 5 d\n      coast: true ")  # the first step 5 d
    assert f"interval: {interval_days} d" in text
    return loads_case(text, "print.yaml")


@pytest.mark.parametrize("integrator", [None, "{use: dp87, rtol: 1.0e-10, atol: 1.0e-10}"])
@pytest.mark.parametrize("days", [5.0, 10.0, 20.0])
def test_a_record_at_every_print_time(days, integrator):
    case = _case(days, integrator)
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    printed = np.asarray(flight.t)[np.asarray(flight.kind) == REC_PRINT] / DAY
    expected = np.arange(days, 500.0 - 1e-9, days)  # the end of the stage (500 d) is its own record
    assert printed == pytest.approx(expected, abs=1e-9)
