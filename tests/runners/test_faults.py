"""Faults that end as results: iterations that end within MAXNUM even when no trajectory
flies, numerical faults and raising plugins that give a failed or not-converged result
with the best trajectory kept, and starts of level 2 and sweeps that keep theirs."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.case.model import PluginUse
from workbench.registry import Registry
from workbench.runners import run
from workbench.runners.level1 import IDLE_LIMIT, SolverOutcome, build
from workbench.runners.univariate import univariate_cycle
from wb_builtin.solvers import _newton_step


def example1_with(text, old, new, registry=None):
    assert old in text
    return loads_case(text.replace(old, new, 1), "x.yaml", registry)


def test_the_reported_hang_ends_within_maxnum(example1_start_text):
    # T/W 1e-12: a Newton step sends the costates to about -6e24, where every univariate
    # increment is lost against X; the search used to loop forever without flying
    case = example1_with(example1_start_text, "thrust_to_weight: 2.0e-4", "thrust_to_weight: 1.0e-12")
    result = run(case)
    assert result.status == "not-converged"
    assert 0 < result.trajectories <= case.level1.maxnum
    assert result.final_flight is not None and result.solution  # the best trajectory is kept
    data = json.loads(result.json_text())  # strict JSON
    assert data["status"] == "not-converged" and data["payload_ratio"] is not None


class _Spin:
    """A solver whose univariate increments have all vanished: without the stall limit it
    would cycle forever, flying nothing."""

    description, options = "spins", ()

    def solve(self, problem, x0):
        best = problem.evaluate(x0)
        steps = np.zeros(len(x0))
        while True:
            best, _ = univariate_cycle(lambda x, b: problem.evaluate(x), best, steps,
                                       lambda c, b: c.tau < b.tau, skipped=problem.check)


class _Repeat:
    """A solver that asks for the same X again and again (each answer is the cached one)."""

    description, options = "repeats", ()

    def solve(self, problem, x0):
        while True:
            problem.evaluate(x0)


class _Raises:
    description, options = "raises", ()

    def solve(self, problem, x0):
        problem.evaluate(x0)  # one trajectory: the best so far
        raise RuntimeError("solver bug")


class _Lapack:
    description, options = "a singular G", ()

    def solve(self, problem, x0):
        problem.evaluate(x0)
        return SolverOutcome(False, "", np.linalg.solve(np.array(1.0), np.ones(1)))  # LinAlgError


REGISTRY = Registry(extra={"solvers": {"spin": _Spin, "repeat": _Repeat, "raises": _Raises,
                                       "lapack": _Lapack}})


def with_solver(case, name):
    return replace(case, level1=replace(case.level1, solver=PluginUse(name)))


@pytest.mark.parametrize("name", ["spin", "repeat"])
def test_an_iteration_that_flies_nothing_stalls(example1, name):
    result = run(with_solver(example1, name), REGISTRY)
    assert result.status == "not-converged"
    assert result.message.startswith(f"the iteration stalled: {IDLE_LIMIT} search steps")
    assert result.trajectories == 1 and result.final_flight is not None


@pytest.mark.parametrize("name", ["spin", "repeat"])
def test_a_stop_request_is_honoured_when_no_trajectory_flies(example1, name):
    asked = []

    def stop():
        asked.append(1)
        return len(asked) > 5  # the first trajectory, then four steps that fly nothing

    result = run(with_solver(example1, name), REGISTRY, should_stop=stop)
    assert result.status == "cancelled" and len(asked) == 6
    assert result.final_flight is not None


def test_a_raising_solver_plugin_is_reported_by_name(example1):
    result = run(with_solver(example1, "raises"), REGISTRY)
    assert result.status == "failed"
    assert result.message.startswith("solver plugin 'raises' raised RuntimeError: solver bug")
    assert result.final_flight is not None and result.trajectories == 1
    assert json.loads(result.json_text())["payload_ratio"] is not None


def test_a_lapack_error_in_the_solver_is_a_failed_result(example1):
    result = run(with_solver(example1, "lapack"), REGISTRY)
    assert result.status == "failed"
    assert "solver plugin 'lapack' stopped on a numerical fault (LinAlgError: 0-dimensional array" in result.message
    assert result.final_flight is not None


def test_newton_steps_on_degenerate_G():
    r = np.array([1.0, 2.0])
    assert _newton_step(np.array(1.0), r) is None  # 0-d: LAPACK refuses it
    assert _newton_step(np.full((2, 2), np.nan), r) is None
    assert _newton_step(np.eye(2), np.array([np.inf, 0.0])) is None
    # singular: the least-squares step, or none in the last-ditch mode (exact)
    assert np.allclose(_newton_step(np.array([[1.0, 0.0], [0.0, 0.0]]), r), [1.0, 0.0])
    assert _newton_step(np.zeros((2, 2)), r, exact=True) is None


def test_a_non_finite_headline_is_null_in_the_json_and_named_in_the_message(example1_start_text):
    """A value that is not finite (here a NaN payload of a flight whose mass went NaN) is
    written as null, the JSON stays strict, and the message names the value."""
    result = run(loads_case(example1_start_text, "x.yaml"))
    f = result.final_flight
    f.y[-1, 6] = math.nan  # the final mass of the kept trajectory, as a NaN escaping a kernel would
    data = json.loads(result.json_text())
    assert data["payload_ratio"] is None and data["final_mass"] is None
    assert "not finite, written as null: " in data["message"] and "payload_ratio" in data["message"]


def test_a_zero_primer_with_zero_lambda_m_fails_one_trajectory(example1_start_text):
    # kappa = 0 exactly, so the engine state asks kappa' = -c (Lambda . Lambda_r) / (m lambda):
    # 0/0 in the compiled kernels (IEEE arithmetic), a non-finite state, a failed trajectory
    case = example1_with(example1_start_text, "lambda_m: 63.3065", "lambda_m: 0")
    _, problem, _ = build(case, Registry())
    ev = problem.evaluate(np.zeros(4))
    assert not ev.flight.ok and ev.tau == math.inf
    assert ev.flight.message == "stage 1: integration failed (non-finite state or vanishing step) at t = 0 s"


def test_a_tiny_mass_ends_as_a_result(example1_start_text):
    # 1e-300 kg: m^2 underflows to 0 in lambda_m' = -mdot c lambda / m^2 (eq. (46c)): an
    # infinite rate in the compiled kernels (IEEE arithmetic), a failed first step
    case = example1_with(example1_start_text, "mass: 1000 kg", "mass: 1e-300 kg")
    result = run(case)
    assert result.status == "not-converged"
    assert "integration failed (non-finite state or vanishing step) at t = 0 s" in result.message
    data = json.loads(result.json_text())  # strict JSON (no NaN), the failed trajectory kept
    assert data["status"] == "not-converged" and data["trajectories"] == 1
    assert result.final_flight is not None and not result.final_flight.ok


def test_a_level2_start_that_fails_keeps_its_best_trajectory(ellipse):
    case = ellipse("""
level2:
  vary:
    - {quantity: "stage[1].duration", perturbation: 1.0e-4}
  objective: r
  tolerance: 1.0e-10
  maxnum: 2
""")
    result = run(case)
    assert result.status == "not-converged" and "MAXNUM = 2" in result.message
    assert result.final_flight is not None and "initial.vy" in result.solution
    assert json.loads(result.json_text())["payload_ratio"] is not None


def test_a_sweep_start_that_fails_keeps_its_best_trajectory(example1_start_text):
    text = example1_start_text.split("\noutput:")[0] + """
  maxnum: 2
sweep:
  scheme: manual
  quantity: stage[1].isp
  values: [5100 s]
"""
    result = run(loads_case(text, "sweep.yaml"))
    assert result.status == "not-converged"
    assert result.final_flight is not None and "costate.lambda_v.x" in result.solution
    data = json.loads(result.json_text())
    assert data["solution"] and data["payload_ratio"] is not None


def test_a_flight_that_fills_the_record_buffer_is_not_taken_for_its_end(example1_start_text, monkeypatch):
    # a point every 1500 s over 500 days: 28 800 records, more than the buffer holds (its
    # growth capped here at the 20 000 it starts with); the last record was at 3.0e7 s,
    # not at the end of the flight (4.32e7 s)
    monkeypatch.setattr("workbench.engine.flight.MAX_RECORDS", 20000)
    case = example1_with(example1_start_text, "  steps: 100 ", "  interval: 1500 s ")
    result = run(case)
    assert result.status == "not-converged" and result.trajectories == 1
    assert "recorded points: the end of the flight is not recorded" in result.message
