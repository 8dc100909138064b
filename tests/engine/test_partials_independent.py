"""The flown trajectory does not depend on whether partials are computed.

With ``error_test: state`` (the default of every integrator) the sensitivity columns ride
on the state's steps outside the step-size test, so Y(X) is one function whether or not
G is integrated alongside: the state block of a flight with partials is the state block of
the same flight without them, bit for bit. With NBODY's rule (``error_test: all``, l. 892:
the partials enter the error test too) the two flights take different steps and their end
values differ by the integrator's error, which is what made Y(X) jump with the step count
(issue 12: 189 km in z at EREF 1e-5).
"""

from dataclasses import replace
from types import MappingProxyType

import numpy as np
import pytest

from workbench.case.model import PluginUse
from workbench.engine.flight import FlightModel
from workbench.kernels.layout import NY


def with_integrator(case, name, **options):
    return replace(case, integrator=PluginUse(name, MappingProxyType(options)))


def both(case):
    model = FlightModel(case)
    inputs = dict(case.inputs)
    plain = model.fly(inputs)
    with_partials = model.fly(inputs, case.level1.vary)
    return plain, with_partials


@pytest.mark.parametrize("integrator, options", [
    ("nbody-rk4", {"eref": 1e-5}),
    ("dop853", {"rtol": 1e-9, "atol": 1e-9}),
    ("dp87", {"rtol": 1e-9, "atol": 1e-9}),
])
def test_state_steps_do_not_see_the_partials(example1, integrator, options):
    plain, partials = both(with_integrator(example1, integrator, **options))
    assert plain.ok and partials.ok and partials.sens is not None
    assert plain.steps == partials.steps and plain.cutbacks == partials.cutbacks
    assert np.array_equal(plain.t, partials.t)
    assert np.array_equal(plain.y[:, :NY], partials.y[:, :NY])
    assert np.array_equal(plain.event_times("engine-switch"), partials.event_times("engine-switch"))


def test_nbody_rule_lets_the_partials_change_the_steps(example1):
    """NBODY's rule (Example 1 as the manual ran it): the same X flies other steps with
    partials, and the end values differ by the integrator's error (about 30 000 km in r
    at EREF 1e-4 after 500 days: the manual's accuracy there is "three or four figures")."""
    plain, partials = both(with_integrator(example1, "nbody-rk4", eref=1e-4, error_test="all"))
    assert plain.steps != partials.steps
    dr = abs(plain.value("r") - partials.value("r"))
    assert dr > 1.0e3  # m: a material difference, not round-off
