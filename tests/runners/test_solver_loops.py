"""The level-1 solvers' own loops end: no crash, no hang, no runaway increments (issue 12).

The starts are the issue's: random costates in pykep's bounds (lambda_v and lambda_r in
[-1, 1], lambda_m in [0, 1], in canonical units M/V, M/L and 1) on a 3-D heliocentric
rendezvous (``cases/rendezvous/earth_to_nea_3d.yaml``) flown by NBODY's RK4 at EREF 1e-5
with NBODY's error test (the partials in the step-size test), solved by ``nbody-hybrid``.
With the generator seeded 1, the solver before this work hung on the 8th start (no new
trajectory for 90 s after 18: the univariate search looping on increments lost against X,
never checking MAXNUM or the stop flag) and raised LinAlgError on the 10th (``_newton``
handed no G from a flight with partials that failed). Both now end as results within
MAXNUM.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.runners import run
from workbench.runners.univariate import univariate_cycle

CASE = Path(__file__).resolve().parents[2] / "cases" / "rendezvous" / "earth_to_nea_3d.yaml"
AU = 1.49597873e11
V = math.sqrt(1.3271244e20 / AU)  # the canonical speed of the issue's set-up
M = 1000.0
MAXNUM = 120


def issue_start(k: int, seed: int = 1) -> dict:
    """The k-th (1-based) random start of the issue's set-up."""
    rng = np.random.default_rng(seed)
    for _ in range(k):
        lv = [float(v) for v in rng.uniform(-1, 1, 3) * M / V]
        lr = [float(v) for v in rng.uniform(-1, 1, 3) * M / AU]
        lm = float(rng.uniform(0, 1))
    return {"lambda_v": lv, "lambda_r": lr, "lambda_m": lm}


def issue_case(k: int, maxnum: int = MAXNUM):
    c = issue_start(k)
    text = CASE.read_text().replace("""    use: dp87
    rtol: 1.0e-11
    atol: 1.0e-11""", """    use: nbody-rk4
    eref: 1.0e-5
    error_test: all""")
    text = text.replace("costates: auto", f"costates:\n  lambda_v: {c['lambda_v']!r}\n  lambda_r: {c['lambda_r']!r}\n"
                        f"  lambda_m: {c['lambda_m']!r}")
    text = text.replace("  tolerance: 1.0e-9", f"  tolerance: 1.0e-6\n  maxnum: {maxnum}\n  solver: {{use: nbody-hybrid}}")
    return loads_case(text, str(CASE))


@pytest.mark.parametrize("k, was", [(8, "hang"), (10, "LinAlgError in _newton")])
def test_random_starts_that_hung_or_crashed_end_as_results(k, was):
    result = run(issue_case(k))
    assert result.status in ("not-converged", "converged"), (was, result.message)
    assert result.trajectories <= MAXNUM
    assert result.message
    assert result.final_flight is not None  # the best trajectory is kept


def test_a_stop_request_ends_the_search_at_once():
    """A stop request from inside the iteration (after 25 trajectories) is honoured by the
    next trajectory the solver asks for: the run is cancelled with the best kept."""
    case = issue_case(8)
    seen = []
    result = run(case, observer=seen.append, should_stop=lambda: len(seen) >= 25)
    assert result.status == "cancelled"
    assert 25 <= result.trajectories <= 26


def test_univariate_increments_are_capped():
    """An objective that improves without end along x: without a cap NBODY's doubling
    reaches 2^n; with the cap the increments stay at it (the search walks in steps of cap)."""
    class Ev:
        def __init__(self, x):
            self.x = x
            self.tau = -float(x[0])  # better the larger x is

    tries = []

    def trial(x, best):
        tries.append(float(x[0]))
        return Ev(x)

    budget = 40
    steps = np.array([1e-3])
    best, _ = univariate_cycle(trial, Ev(np.zeros(1)), steps, lambda c, b: c.tau < b.tau,
                               may_try=lambda: len(tries) < budget, cap=np.array([1.0]))
    increments = np.diff([0.0] + tries)
    assert np.max(np.abs(increments)) <= 1.0 + 1e-12
    assert best.x[0] <= budget * 1.0
    # and without the cap the same search doubles past 1e8 (the issue's 0.018 -> -1e14)
    tries.clear()
    best, _ = univariate_cycle(trial, Ev(np.zeros(1)), np.array([1e-3]), lambda c, b: c.tau < b.tau,
                               may_try=lambda: len(tries) < budget)
    assert best.x[0] > 1e8
