"""``costates: auto``: level 1 without any costate input (normalized starts, the smoothing
homotopy, multi-start on a study executor), and the case syntax with its messages.

Truth: the manual's Example 1 start problem (payload ratio 0.6285279, DELV 22769.807 m/s,
l. 1748), the same 3-D rendezvous solved from given costates (the exact-switch solution
the homotopy must reach), and the optimality of the result (the case's own level 1 at
tau < TOLER with the exact switches).
"""

from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from workbench.case import load_case, loads_case
from workbench.errors import CaseError
from workbench.runners import run
from workbench.runners.multistart import StartOutcome, distinct_optima, rank, run_auto

ROOT = Path(__file__).resolve().parents[2]
RENDEZVOUS = ROOT / "cases" / "rendezvous" / "earth_to_nea_3d.yaml"
EXAMPLE1_AUTO = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start_auto.yaml"
EXAMPLE2_AUTO = ROOT / "cases" / "nbody" / "example2_solar_probe_auto.yaml"
EXAMPLE3_AUTO = ROOT / "cases" / "nbody" / "example3_jupiter_capture_auto.yaml"


def _runners(case, space, registry):
    """The point runners of one start's problems, as solve_start makes them."""
    from workbench.runners.points import PointRunner

    def runner_of(c):
        r = PointRunner(c, registry, None, None, space.spec.criterion, maxnum=case.level1.maxnum)
        r.problem.min_radius = r.model.environment(dict(c.inputs)).radius or None
        return r
    return runner_of


def with_start(case, **changes):
    return replace(case, level1=replace(case.level1, start=replace(case.level1.start, **changes)))


@pytest.fixture(scope="module")
def rendezvous():
    """The 3-D rendezvous, two seeded starts through the homotopy, in this process."""
    case = with_start(load_case(RENDEZVOUS), samples=2, seed=0, workers=1)
    return case, run(case)


def test_the_rendezvous_is_solved_without_costates(rendezvous):
    case, result = rendezvous
    assert result.status == "converged", result.message
    start = result.start
    assert start["method"] == "both" and start["converged"] == 2 and start["won"] in (1, 2)
    assert len(start["optima"]) == 1 and start["optima"][0]["switches"] == result.final_flight.switches
    # the case's own problem (NOPT 1, exact switches) holds at its tolerance
    assert result.achieved["x"] == pytest.approx(9.39730183e10, abs=1.5e11 * 1e-9 * 3)
    assert result.achieved["vz"] == pytest.approx(2558.7992, abs=29784.69 * 1e-9 * 3)
    assert set(result.solution) == set(case.level1.vary)


def test_the_homotopy_ends_within_a_gram_of_the_exact_switches(rendezvous):
    """At epsilon = 1e-6 the smoothed solution's final mass is within 1e-3 kg of the
    exact-switch solution's (the issue's check; 2.9e-4 kg measured)."""
    _, result = rendezvous
    for s in result.start["starts"]:
        assert s["status"] == "converged"
        assert s["homotopy"]["epsilon"] == pytest.approx(1e-6)
        assert abs(s["homotopy"]["smoothed_final_mass"] - s["final_mass"]) < 1e-3  # kg


def test_the_solution_is_the_one_given_costates_give(rendezvous):
    """The rendezvous solved as an ordinary case from the auto solution's costates (rounded
    to 4 digits, as a user would copy them): the same trajectory, to 1 g of final mass."""
    case, result = rendezvous
    lv = [round(result.solution[f"costate.lambda_v.{a}"], 6) for a in "xyz"]
    lr = [float(f"{result.solution[f'costate.lambda_r.{a}']:.4e}") for a in "xyz"]
    lm = result.start["costates"]["costate.lambda_m"]
    text = RENDEZVOUS.read_text().replace("costates: auto", f"costates:\n  lambda_v: {lv}\n  lambda_r: {lr}\n"
                                          f"  lambda_m: {lm!r}")
    given = run(loads_case(text, str(RENDEZVOUS)))
    assert given.status == "converged"
    assert given.headline()["final_mass"] == pytest.approx(result.headline()["final_mass"], abs=1e-3)


def test_the_result_records_which_start_won(rendezvous):
    import json

    _, result = rendezvous
    data = json.loads(result.json_text())
    assert data["start"]["won"] == result.start["won"]
    assert [s["index"] for s in data["start"]["starts"]] == [1, 2]
    assert "won (both;" in data["message"]


def test_example1_start_problem_without_lamda():
    """Example 1's start problem from four seeded normalized starts: the manual's optimum,
    payload ratio 0.6285279 and DELV 22769.807 m/s (l. 1748), two switches."""
    result = run(load_case(EXAMPLE1_AUTO))
    assert result.status == "converged", result.message
    h = result.headline()
    assert abs(h["payload_ratio"] - 0.6285279) < 2e-4
    assert abs(h["delta_v"] - 22769.807) < 10.0  # m/s
    assert result.final_flight.switches == 2
    assert max(o["criterion"] for o in result.start["optima"]) == pytest.approx(h["payload_ratio"], abs=1e-6)


def test_example2_optimum_without_the_alternative_set():
    """Example 2 (no coast arcs: multi-start on its own problem, psi0 and psi_dot0 from the
    starts, the launch speed from the case's guess): the manual's solution, payload ratio
    0.05638 accurate (0.056444 printed at TOLER 1e-3, l. 1938), psi0 near -88.27 deg."""
    import math

    result = run(load_case(EXAMPLE2_AUTO))
    assert result.status == "converged", result.message
    assert abs(result.headline()["payload_ratio"] - 0.05638) < 5e-5
    assert abs(math.degrees(result.solution["psi0"]) + 88.27) < 2.0
    assert result.start["converged"] >= 1 and len(result.start["optima"]) >= 1


def test_example3_optimum_without_the_alternative_set():
    """Example 3 (seven variables, four transversality conditions) from normalized starts:
    the homotopy on the costates with the vehicle at the case's first guesses, then the
    case's own problem with NBODY's iterator: the manual's optimum, payload ratio 0.04976
    and Isp 3100.2576 s (l. 2449-2501)."""
    result = run(load_case(EXAMPLE3_AUTO))
    assert result.status == "converged", result.message
    assert abs(result.headline()["payload_ratio"] - 0.04976) < 5e-5
    assert abs(result.solution["stage[1].isp"] - 3100.2576) < 1.0  # s
    assert result.start["method"] == "homotopy" and result.start["converged"] == 1


def test_the_starts_are_independent_of_the_executor(rendezvous):
    """A start is a pure function of (case, direction): two threads give the result of one
    process, start by start."""
    case, serial = rendezvous
    with ThreadPoolExecutor(2) as pool:
        pooled = run_auto(case, executor=pool)
    assert pooled.start["won"] == serial.start["won"]
    for a, b in zip(pooled.start["starts"], serial.start["starts"]):
        assert a["final_mass"] == b["final_mass"] and a["runs"] == b["runs"]


def test_multistart_on_the_exact_problem_with_a_process_pool():
    """Multi-start (no smoothing) on the default process pool: each start reaches the exact
    problem's solution, the same as the homotopy's (1 g)."""
    case = with_start(load_case(RENDEZVOUS), method="multistart", samples=2, seed=0, workers=2)
    result = run(case)
    assert result.start["solved"] == 2
    done = [s for s in result.start["starts"] if s["status"] == "converged"]
    assert done, result.message
    assert result.status == "converged"
    assert result.headline()["final_mass"] == pytest.approx(837.1708, abs=1e-3)  # kg, the homotopy's (above)


def test_distinct_optima_are_grouped_by_criterion_and_switches():
    outs = [StartOutcome(1, "converged", "", "homotopy", criterion=0.4734653, switches=3),
            StartOutcome(2, "converged", "", "homotopy", criterion=0.6285159, switches=2),
            StartOutcome(3, "not-converged", "", "homotopy"),
            StartOutcome(4, "converged", "", "homotopy", criterion=0.6285159 + 1e-9, switches=2)]
    ranked = rank(outs, maximize=True)
    assert [o.index for o in ranked] == [4, 2, 1]
    optima = distinct_optima(ranked)
    assert [(o["switches"], sorted(o["starts"])) for o in optima] == [(2, [2, 4]), (3, [1])]


# --- the case syntax ---------------------------------------------------------------------
def rendezvous_text(**replacements):
    text = RENDEZVOUS.read_text()
    for a, b in replacements.items():
        assert a in text
        text = text.replace(a, b)
    return text


def test_auto_with_its_defaults():
    case = loads_case(rendezvous_text(), "r.yaml")
    s = case.level1.start
    assert (s.method, s.samples, s.seed, s.smoothing, s.epsilon, s.epsilon_start) == ("both", 8, 0, "log", 1e-6, 1.0)
    assert s.thrust_start == 0.5 and s.draw == "orbit-rate"
    assert loads_case(rendezvous_text(**{"  tolerance: 1.0e-9": "  tolerance: 1.0e-9\n  start: {draw: sphere}"}),
                      "r.yaml").level1.start.draw == "sphere"
    assert s.solver.name == "trust-region" and case.costate_form == "direct"


@pytest.mark.parametrize("old, new, where, says", [
    ("costates: auto", "costates: automatic", "r.yaml:36: costates:", "or auto, got 'automatic'"),
    ("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {method: fastest}", "r.yaml:48: level1.start.method:",
     "expected one of homotopy, multistart, both"),
    ("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {samples: 0}", "r.yaml:48: level1.start.samples:",
     "expected a whole number >= 1"),
    ("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {epsilon: 2}", "r.yaml:48: level1.start.epsilon:",
     "expected a value <= 0.5"),
    ("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {thrust_start: 0}",
     "r.yaml:48: level1.start.thrust_start:", "expected a value > 0"),
    ("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {draw: cube}", "r.yaml:48: level1.start.draw:",
     "expected one of orbit-rate, sphere"),
    ("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {seeds: 3}", "r.yaml:48: level1.start.seeds:",
     "unknown key 'seeds'"),
    ("      coast: true", "      coast: false", "r.yaml:48: level1.start.method:", "no optimally steered stage has coast"),
])
def test_bad_start_sections_are_located(old, new, where, says):
    text = rendezvous_text(**{old: new})
    if "coast: false" in new:
        text = text.replace("  tolerance: 1.0e-9", "  tolerance: 1.0e-9\n  start: {method: homotopy}")
    with pytest.raises(CaseError) as err:
        loads_case(text, "r.yaml")
    message = str(err.value)
    assert message.startswith(where) and says in message, message


def test_start_needs_auto_and_auto_needs_level1():
    given = "costates:\n  lambda_v: [0.01, 0.02, 0.0]\n  lambda_r: [0, 0, 0]\n  lambda_m: 1"
    with pytest.raises(CaseError, match=r"level1\.start: needs costates: auto"):
        loads_case(rendezvous_text(**{"costates: auto": given, "  tolerance: 1.0e-9":
                                      "  tolerance: 1.0e-9\n  start: {samples: 3}"}), "r.yaml")
    text = RENDEZVOUS.read_text().split("\nlevel1:")[0]
    with pytest.raises(CaseError, match=r"costates: auto needs a level-1 problem"):
        loads_case(text, "r.yaml")


def test_directions_on_the_sphere_are_uniform():
    """``level1.start.draw: sphere``: unit vectors whose mean over many draws is near 0 and
    whose components have variance 1/n (uniform on S^(n-1))."""
    from workbench.engine.flight import FlightModel
    from workbench.runners.starts import CostateStarts

    case = load_case(RENDEZVOUS)
    space = CostateStarts(case, FlightModel(case))
    d = space.draw(np.random.default_rng(0), 4000, orbit_rate=False)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.all(np.abs(d.mean(axis=0)) < 0.05)
    assert np.allclose(d.var(axis=0), 1.0 / d.shape[1], rtol=0.1)


def test_directions_tie_the_primer_rate_to_the_orbit():
    """The default draw (``orbit-rate``): unit vectors whose position costates have |Lambda_r|
    = w |Lambda| (canonical units), w log-uniform from 1/3 to 3 of the orbit's rate (mean of
    ln w 0, variance (ln 9)^2 / 12), with Lambda, Lambda_r and the whole pointing every way
    (each block's unit vector has mean near 0); with the cost multiplier, nu0 >= 0 last."""
    import math

    from workbench.engine.flight import FlightModel
    from workbench.runners.starts import CostateStarts

    case = load_case(RENDEZVOUS)
    space = CostateStarts(case, FlightModel(case))
    assert case.level1.start.draw == "orbit-rate"  # the default
    d = space.draw(np.random.default_rng(0), 4000, multiplier=True)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0) and np.all(d[:, -1] >= 0.0)
    lv = d[:, [space.direct.index(f"costate.lambda_v.{a}") for a in "xyz"]]
    lr = d[:, [space.direct.index(f"costate.lambda_r.{a}") for a in "xyz"]]
    w = np.log(np.linalg.norm(lr, axis=1) / np.linalg.norm(lv, axis=1))
    assert w.min() >= -math.log(3.0) - 1e-12 and w.max() <= math.log(3.0) + 1e-12
    assert abs(w.mean()) < 0.03 and w.var() == pytest.approx(math.log(9.0) ** 2 / 12.0, rel=0.05)
    for block in (lv, lr, d[:, :-1]):
        unit = block / np.linalg.norm(block, axis=1)[:, None]
        assert np.all(np.abs(unit.mean(axis=0)) < 0.05)
    # drawn start by start: the first 20 of 4000 are the 20 starts of the same seed
    assert np.array_equal(space.draw(np.random.default_rng(0), 20, multiplier=True), d[:20])


def test_the_starts_run_on_a_dask_cluster(rendezvous):
    """Any concurrent.futures.Executor serves: a local Dask cluster's (DESIGN.md sec. 6),
    with the same starts' outcomes as one process."""
    distributed = pytest.importorskip("distributed")
    case, serial = rendezvous
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        result = run_auto(case, executor=client.get_executor())
    assert result.status == "converged"
    assert [s["final_mass"] for s in result.start["starts"]] == [s["final_mass"] for s in serial.start["starts"]]


def test_a_sweep_starts_from_the_costates_auto_finds():
    """costates: auto before a sweep: the start problem is solved first (Example 1's optimum,
    0.6285279, l. 1748), then the sweep goes on from its solution (theta 138 -> 137 deg)."""
    text = EXAMPLE1_AUTO.read_text().split("\noutput:")[0] + """
sweep:
  scheme: manual
  quantity: target.theta
  values: [137 deg]
"""
    result = run(loads_case(text, str(EXAMPLE1_AUTO)))
    assert result.status == "converged", result.message
    assert result.start["won"] is not None
    first, second = result.points
    assert abs(first.payload_ratio - 0.6285279) < 2e-4
    assert second.converged and abs(second.payload_ratio - first.payload_ratio) < 0.02  # 0.62296 measured


@pytest.mark.parametrize("integrator, tolerance", [
    ("use: dp87\n    rtol: 1.0e-12\n    atol: 1.0e-12", 1e-10),
    ("use: nbody-rk4\n    eref: 1.0e-5", 1e-8),   # the EREF, partials out of the step test
])
def test_level1_converges_tightly_where_the_integrator_allows(rendezvous, integrator, tolerance):
    """From the auto solution's costates rounded to 4 digits: tau below 1e-10 with RK8(7) at
    1e-12, and below 1e-8 with NBODY's RK4 at EREF 1e-5, the partials out of the step test
    (the issue reports "both schemes bogged down" at 1e-7 and tighter under NBODY's rule)."""
    _, result = rendezvous
    inputs = result.final_flight.inputs
    lv = [float(f"{inputs[f'costate.lambda_v.{a}']:.4e}") for a in "xyz"]
    lr = [float(f"{inputs[f'costate.lambda_r.{a}']:.4e}") for a in "xyz"]
    text = RENDEZVOUS.read_text().replace("costates: auto", f"costates:\n  lambda_v: {lv}\n  lambda_r: {lr}\n"
                                          f"  lambda_m: {inputs['costate.lambda_m']!r}")
    text = text.replace("use: dp87\n    rtol: 1.0e-11\n    atol: 1.0e-11", integrator)
    text = text.replace("  tolerance: 1.0e-9", f"  tolerance: {tolerance!r}")
    given = run(loads_case(text, str(RENDEZVOUS)))
    assert given.status == "converged", given.message
    assert given.records[-1].error < tolerance


def test_a_start_that_burns_out_converges_through_the_thrust_continuation():
    """Example 1's engine burns 1.7 vehicle masses in 500 days at full thrust: seed 12's fourth
    direction fails both full-thrust homotopies (nu0 free, nu0 = 1); the third try, from half
    the thrust grown back to the case's with epsilon, converges, and the solution is the
    case's problem: flown at T/W = 2e-4, at the manual's end conditions (l. 1646-1666:
    r = 7.0528e11 m, v = 16570 m/s, gamma = 30 deg, theta = 138 deg) within TOLER times
    their weights."""
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry
    from workbench.runners.level1 import build
    from workbench.runners.multistart import StartOutcome, StartTask, _homotopy, solve_start
    from workbench.runners.starts import CostateStarts

    case = load_case(EXAMPLE1_AUTO)
    registry = default_registry()
    direction = CostateStarts(case, FlightModel(case, registry)).draw(np.random.default_rng(12), 4,
                                                                       multiplier=True)[3]
    # the drawn direction through the two full-thrust formulations alone (solve_start would
    # go on to the primer's reflections)
    plain = with_start(case, thrust_start=1.0)
    space = CostateStarts(plain, FlightModel(plain, registry))

    runner_of = _runners(plain, space, registry)

    without = StartOutcome(4, "not-converged", "", "homotopy")
    assert _homotopy(space, space.spec, runner_of, direction, without) is None
    assert "nu0 = 1:" in without.message and "thrust from" not in without.message
    out = solve_start(StartTask(case, 4, direction, "homotopy"), registry)
    assert out.converged and "reflection" not in out.message, out.message
    f = out.flight
    assert f.inputs["stage[1].thrust_to_weight"] == 2.0e-4
    problem = build(case, registry)[1]  # the case's end conditions and weights (eq. (94))
    for name, target, weight in zip(problem.outputs, problem.targets, problem.weights):
        assert abs(f.value(name) - target) < case.level1.tolerance * weight, name


def test_without_coast_arcs_the_costates_are_solved_first():
    """Example 2 (no coast arcs): seed 12's 86th direction stalls on the case's own problem
    (tau ~ 0.03); solved first for the flyby conditions (69) alone, psi0 and psi_dot0 with the
    launch speed held, then with the radius moved from where that trajectory ends to 0.1 AU,
    it converges to the manual's solution (payload ratio 0.05638 accurate, 0.056444 printed
    at TOLER 1e-3, l. 1938; psi0 -88.27 deg, l. 1848)."""
    import math

    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry
    from workbench.runners.multistart import StartTask, solve_start
    from workbench.runners.points import PointRunner
    from workbench.runners.starts import CostateStarts

    case = load_case(EXAMPLE2_AUTO)
    registry = default_registry()
    space = CostateStarts(case, FlightModel(case, registry))
    first, states = space.costate_problem()
    assert first.level1.vary == ("psi0", "psi_dot0") and states == ["r"]
    assert [m.quantity for m in first.level1.match] == ["primer_over_lambda_m.x", "primer_over_lambda_m.y"]
    assert space.thrust_input() == ("electric.power", 10000.0)  # POWER, 10 kW: what thrust_start would scale
    direction = space.draw(np.random.default_rng(12), 86)[85]
    plain = PointRunner(space.own_case(space.spec.solver), registry)
    plain.problem.set_parameters(space.case_inputs(plain.model, space.direct_inputs(direction), neutral=True))
    plain.start({}, first=True)
    assert not plain.finish(plain.problem.x0()).converged
    out = solve_start(StartTask(case, 86, direction, "exact"), registry)
    assert out.converged and "reflection" not in out.message, out.message
    assert abs(out.payload_ratio - 0.05638) < 5e-5
    assert abs(math.degrees(out.inputs["psi0"]) + 88.27) < 2.0
    assert CostateStarts(load_case(EXAMPLE1_AUTO), FlightModel(load_case(EXAMPLE1_AUTO), registry)) \
        .costate_problem() is None  # coast arcs: the homotopy's normalized problem instead


def test_without_coast_arcs_a_start_tries_its_primer_reflections():
    """Example 2, seed 12's 26th direction: its two steps fail as drawn; reflected (-Lambda:
    the first thrust the other way, turning the other way) they reach the manual's solution
    (payload ratio 0.05638 accurate, l. 1938). The reflections flip the signs of Lambda and
    Lambda_r and keep lambda_m."""
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry
    from workbench.runners.multistart import StartOutcome, StartTask, _costates_first, solve_start
    from workbench.runners.starts import CostateStarts

    case = load_case(EXAMPLE2_AUTO)
    registry = default_registry()
    space = CostateStarts(case, FlightModel(case, registry))
    direction = space.draw(np.random.default_rng(12), 26)[25]
    signs = [np.sign(r / direction) for r in space.reflections(direction)]
    lm = space.direct.index("costate.lambda_m")
    assert space.direct[:3] == ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x"]
    assert [list(s) for s in signs] == [[-1, -1, -1, 1], [1, 1, -1, 1], [-1, -1, 1, 1]] and lm == 3

    runner_of = _runners(case, space, registry)

    model = runner_of(space.own_case(space.spec.solver)).model
    drawn = StartOutcome(26, "not-converged", "", "exact")
    assert _costates_first(space, space.spec, runner_of, space.case_inputs(
        model, space.direct_inputs(direction), neutral=True), drawn) is None
    assert "step fell below" in drawn.message, drawn.message
    out = solve_start(StartTask(case, 26, direction, "exact"), registry)
    assert out.converged and "reflection 3 of the primer" in out.message, out.message
    assert abs(out.payload_ratio - 0.05638) < 5e-5


def test_a_homotopy_start_tries_its_primer_reflections():
    """Example 3, seed 12's second direction: all four homotopy formulations stall from the
    primer as drawn (solve_start tries a reflection only then); its first reflection
    (-Lambda, -Lambda_r) converges, to the same optimum of the starts' problem (the vehicle
    at the case's guesses) as the first direction reaches without a reflection, within 2e-5
    in payload ratio (0.02 kg of the 1000 kg vehicle)."""
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry
    from workbench.runners.multistart import StartTask, solve_start
    from workbench.runners.starts import CostateStarts

    case = load_case(EXAMPLE3_AUTO)
    registry = default_registry()
    space = CostateStarts(case, FlightModel(case, registry))
    first, second = space.draw(np.random.default_rng(12), 2, multiplier=True)
    out = solve_start(StartTask(case, 2, second, "homotopy"), registry)
    assert out.converged and "reflection 1 of the primer" in out.message, out.message
    ref = solve_start(StartTask(case, 1, first, "homotopy"), registry)
    assert ref.converged and "reflection" not in ref.message
    assert abs(out.payload_ratio - ref.payload_ratio) < 2e-5


def test_a_start_far_from_the_orbit_rate_is_tried_at_it():
    """Example 2, seed 12's 22nd direction turns at 2.43 times the orbit's rate (|Lambda_r| /
    |Lambda| in canonical units); its two steps fold from the start and from its three
    reflections. At the orbit's rate (Lambda_r rescaled to |Lambda|, Lambda and lambda_m
    kept, the whole normalized again) and reflected (-Lambda, -Lambda_r), they converge:
    the case's own problem at the flyby radius 0.1 AU within TOLER times its weight."""
    from workbench.engine.flight import FlightModel
    from workbench.registry import default_registry
    from workbench.runners.level1 import build
    from workbench.runners.multistart import StartTask, solve_start
    from workbench.runners.starts import CostateStarts

    case = load_case(EXAMPLE2_AUTO)
    registry = default_registry()
    space = CostateStarts(case, FlightModel(case, registry))
    direction = space.draw(np.random.default_rng(12), 22)[21]
    assert space.primer_rate(direction) == pytest.approx(2.43, abs=0.01)
    rated = space.at_orbit_rate(direction)
    assert space.primer_rate(rated) == pytest.approx(1.0, abs=1e-12) and np.linalg.norm(rated) == pytest.approx(1.0)
    keep = [space.direct.index(n) for n in ("costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_m")]
    assert np.allclose(rated[keep] / np.linalg.norm(rated[keep]), direction[keep] / np.linalg.norm(direction[keep]))
    assert space.at_orbit_rate(space.at_orbit_rate(direction) * 1.0) is None  # within 10 %: nothing to retry

    out = solve_start(StartTask(case, 22, direction, "exact"), registry)
    assert out.converged, out.message
    assert "the start at the orbit's rate, reflection 1 of its primer" in out.message, out.message
    problem = build(case, registry)[1]
    i = problem.outputs.index("r")
    assert abs(out.flight.value("r") - problem.targets[i]) < case.level1.tolerance * problem.weights[i]
