"""MAESTRO's integrators: Sarafyan's RK7(4) (RKSEVN) and the 12th-order summed
Stormer-Cowell / Adams predictor-corrector (TWELVE).

References: the rooted-tree order conditions (as for the other tableaus), the observed
orders on a Kepler orbit against the universal-variable solution of workbench.astro, the
printed Table I of TWELVE (l. 8966-8978) and the exactness of the summed forms on
polynomials, computed here in double precision.
"""

import math

import numpy as np

D = np.zeros(1, dtype=np.int64)  # the discrete state the kernels hand to the right-hand side
import pytest
from numba import njit

from test_tableaus import _kepler_error, worst_defect
from workbench import astro
from workbench.kernels import multistep as MS
from workbench.kernels import multistep_coefficients as MC
from workbench.kernels import tableaus as T


def test_sarafyan_order_conditions_and_the_k3_correction():
    """The 7th-order weights satisfy every condition through order 7 (85 trees) and not
    order 8; the embedded (K0 + 4 K2 + K3)/6 is of order 4 exactly, the printed
    (K0 + 4 K2 + K4)/6 of order 1 only (inventory sec. 3.11)."""
    assert np.abs(T.SARAFYAN_A.sum(axis=1) - T.SARAFYAN_C).max() < 1e-15
    assert worst_defect(T.SARAFYAN_A, T.SARAFYAN_B, 7) < 1e-14
    assert worst_defect(T.SARAFYAN_A, T.SARAFYAN_B, 8) > 1e-6
    assert worst_defect(T.SARAFYAN_A, T.SARAFYAN_B4, 4) < 1e-15
    assert worst_defect(T.SARAFYAN_A, T.SARAFYAN_B4, 5) > 1e-4
    assert worst_defect(T.SARAFYAN_A, T.SARAFYAN_B4_PRINTED, 1) < 1e-15
    assert worst_defect(T.SARAFYAN_A, T.SARAFYAN_B4_PRINTED, 2) > 1e-2


def test_sarafyan_observed_order_7_on_a_kepler_orbit():
    """Fixed steps of 1/16 to 1/128 of a circular orbit's period: the fitted slope of
    log error against log steps is 7 or a little more (measured 7.78: the errors fall
    from 3.6e-6 to 3.4e-13, by 225, 228 and 202 per halving; the order-8 defects are
    small, as RK8(7)13M's slope of 8.84 in test_tableaus)."""
    steps = np.array([16, 32, 64, 128])
    errors = np.array([_kepler_error(T.SARAFYAN_A, T.SARAFYAN_B, n) for n in steps])
    slope = -np.polyfit(np.log2(steps), np.log2(errors), 1)[0]
    assert 7.0 < slope < 8.2, (errors, slope)


def test_sarafyan_plugin_flies_a_kepler_orbit():
    """The ``maestro-rk7`` integrator plugin on the engine: one revolution of a two-body
    lunar orbit at rtol 1e-10 comes back to the conic's state (workbench.astro.kepler)
    within 1e-3 m."""
    from workbench.case import loads_case
    from workbench.engine.flight import FlightModel

    from workbench.constants import mu_of

    mu = mu_of("moon")  # the point-mass term's Moon (Table I)
    r0, v0 = np.array([1.9e6, 0.0, 0.0]), np.array([0.0, 1400.0, 700.0])
    period = astro.period(mu, astro.elements(mu, r0, v0))
    case = loads_case(f"""
name: kepler
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: moon
  integrator: {{use: maestro-rk7, rtol: 1.0e-10, atol: 1.0e-6}}
vehicle:
  stages:
    - duration: {period} s
      mass: 100 kg
      steering: none
initial_state:
  position: [1.9e6 m, 0 m, 0 m]
  velocity: [0 m/s, 1400 m/s, 700 m/s]
""", "kepler.yaml")
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    r, v = astro.kepler(mu, r0, v0, flight.final_t)
    assert np.linalg.norm(flight.final_y[:3] - r) < 1e-3
    assert np.linalg.norm(flight.final_y[3:6] - v) < 1e-6


def test_twelve_coefficients_against_table_one():
    """The exact rationals reproduce the printed Table I to 2e-16 relative (one ulp), except beta_4
    (printed .456997940716690716, exact 6073979/13305600 = .456497940716690698: the
    misprint, 1.1e-3 relative) and beta_6 (1.2e-14); sum beta = 1/12, sum beta* = 1/2."""
    for name, exact in (("alpha", MC.ALPHA), ("alpha_star", MC.ALPHA_STAR), ("beta", MC.BETA),
                        ("beta_star", MC.BETA_STAR)):
        for i, (x, printed) in enumerate(zip(exact, MC.PRINTED[name])):
            rel = abs(float(x) - printed) / abs(printed)
            if name == "beta" and i == 3:
                assert rel == pytest.approx(1.095e-3, rel=1e-3)
            elif name == "beta" and i == 5:
                assert rel < 2e-14
            else:
                assert rel < 2e-16, (name, i, rel)
    assert MC.BETA[3] == MC.Fr(6073979, 13305600)
    assert sum(MC.BETA) == MC.Fr(1, 12) and sum(MC.BETA_STAR) == MC.Fr(1, 2)


@njit
def _poly_acc(t, y, v, d, a):
    # y'' of y = sum_p c_p t^p with the coefficients held in v's companion array; here the
    # acceleration of y(t) = sum_{p=2}^{DEG} t^p / p!: y'' = sum_{p=0}^{DEG-2} t^p / p!
    s = 0.0
    term = 1.0
    for p in range(int(y[1]) - 1):
        s += term
        term *= t / (p + 1)
    a[0] = s
    a[1] = 0.0


def _poly(deg, t):
    return sum(t ** p / math.factorial(p) for p in range(2, deg + 1))


def _dpoly(deg, t):
    return sum(t ** (p - 1) / math.factorial(p - 1) for p in range(2, deg + 1))


@pytest.mark.parametrize("deg", [2, 5, 8, 11, 12])
def test_twelve_exact_on_polynomials_through_degree_11(deg):
    """y = sum_{p=2}^{deg} t^p/p! from exact back values, 30 steps of h = 1: exact to
    rounding through degree 11 (measured 2.2e-16 relative in y, 2.8e-16 in y'), in error
    at degree 12 (3.4e-7 relative in y; y' by Adams-Moulton is still exact there)."""
    h = 1.0
    F = np.zeros((10, 2))
    for j in range(10):
        _poly_acc(j * h, np.array([0.0, float(deg)]), np.zeros(2), D, F[j])
    y = np.array([_poly(deg, 9 * h), float(deg)])
    v = np.array([_dpoly(deg, 9 * h), 0.0])
    n = 30
    oy, ov = np.zeros((n, 2)), np.zeros((n, 2))
    MS.march_second_order(_poly_acc, 9 * h, F, y, v, D, h, n, 1e-16, 3, oy, ov)
    t = 9 * h + h * np.arange(1, n + 1)
    ey = max(abs(oy[k, 0] - _poly(deg, t[k])) / _poly(deg, t[k]) for k in range(n))
    ev = max(abs(ov[k, 0] - _dpoly(deg, t[k])) / _dpoly(deg, t[k]) for k in range(n))
    if deg <= 11:
        assert ey < 1e-14 and ev < 1e-14, (ey, ev)
    else:
        assert ey > 1e-8, ey


@njit
def _kepler(t, y, v, d, a):
    r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2]
    r3 = r2 * math.sqrt(r2)
    for i in range(3):
        a[i] = -y[i] / r3


def _twelve_kepler_error(per_rev, exact_start=True):
    """Position error after four revolutions of a circular orbit (mu = r = 1)."""
    r0, v0 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    h = 2 * math.pi / per_rev
    n = 4 * per_rev - 9
    F = np.zeros((10, 3))
    if exact_start:
        for j in range(10):
            r, v = astro.kepler(1.0, r0, v0, j * h)
            _kepler(0.0, r, v, D, F[j])
        y, v = (x.copy() for x in astro.kepler(1.0, r0, v0, 9 * h))
    else:
        y, v = np.zeros(3), np.zeros(3)
        MS.start_second_order(_kepler, 0.0, r0, v0, D, h, F, y, v)
    oy, ov = np.zeros((n, 3)), np.zeros((n, 3))
    MS.march_second_order(_kepler, 9 * h, F, y, v, D, h, n, 1e-14, 3, oy, ov)
    r, _ = astro.kepler(1.0, r0, v0, (n + 9) * h)
    return float(np.linalg.norm(oy[-1] - r))


def test_twelve_observed_order_12_on_a_kepler_orbit():
    """Exact back values, 32 to 64 steps per revolution: slope 12 (measured 12.1; the
    errors 8.3e-9 to 1.9e-12 of the radius). With the RK7 half-step start-up the same
    runs agree to 1 % (the start-up's 18 RK7 steps add less than the multistep error)."""
    steps = np.array([32, 40, 48, 64])
    errors = np.array([_twelve_kepler_error(n) for n in steps])
    slope = -np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert 11.5 < slope < 12.8, (errors, slope)
    for n, e in zip(steps[:2], errors[:2]):
        assert _twelve_kepler_error(n, exact_start=False) == pytest.approx(e, rel=0.05)


@njit
def _burn(t, y, v, d, a):
    """A Kepler orbit with a constant push switched on at t = 2 (a discontinuity): on from
    the second segment on (d[0], the driver's segment index), or by the time alone."""
    r2 = y[0] * y[0] + y[1] * y[1]
    r3 = r2 * math.sqrt(r2)
    a[0] = -y[0] / r3
    a[1] = -y[1] / r3 + (1e-3 if (d[0] >= 1 if d[0] >= 0 else t > 2.0) else 0.0)


@njit
def _burn_by_time(t, y, v, d, a):
    _burn(t, y, v, np.array([-1]), a)


def test_twelve_restarts_at_a_discontinuity():
    """A push switched on at t = 2: with a new start-up there the run matches scipy's
    DOP853 (rtol 1e-13, each side its own interval) to 1e-10 (measured 1.8e-13); across
    the discontinuity without one it is off by more than 1e-8 (measured 3.7e-5)."""
    from scipy.integrate import solve_ivp

    def f(t, s, seg):
        a = np.zeros(2)
        _burn(t, s[:2], s[2:], np.array([seg]), a)
        return np.concatenate([s[2:], a])

    s0 = np.array([1.0, 0.0, 0.0, 1.0])
    ref = solve_ivp(f, (0.0, 2.0), s0, method="DOP853", rtol=1e-13, atol=1e-15, args=(0,)).y[:, -1]
    ref = solve_ivp(f, (2.0, 6.0), ref, method="DOP853", rtol=1e-13, atol=1e-15, args=(1,)).y[:, -1]
    t, y, v, misses = MS.integrate_second_order(_burn, 0.0, s0[:2], s0[2:], 0.02, 6.0, discontinuities=(2.0,))
    assert t[-1] == pytest.approx(6.0, abs=1e-12) and 2.0 in list(np.round(t, 12))
    assert np.abs(y[-1] - ref[:2]).max() < 1e-10
    t2, y2, v2, _ = MS.integrate_second_order(_burn_by_time, 0.0, s0[:2], s0[2:], 0.02 * 1.0001, 6.0)
    assert np.abs(y2[-1] - ref[:2]).max() > 1e-8


_TWELVE_CASE = """
name: twelve
EPOCH
model:
  dimensions: 3
  EPHEMERIS
  forces:
    - use: point-mass
      body: moon
FORCES
  integrator: INTEGRATOR
vehicle:
  stages:
    - duration: DURATION s
      mass: 331.4 kg
      steering: none
      step: STEP s
initial_state:
  position: [1.9e6 m, 0 m, 0 m]
  velocity: VELOCITY
output:
  interval: 1000 s
"""


def _twelve_flight(integrator, step, duration, forces="    - use: approach\n", epoch="", ephemeris="",
                   velocity="[100 m/s, 1400 m/s, 700 m/s]"):
    from workbench.case import loads_case
    from workbench.engine.flight import FlightModel

    text = (_TWELVE_CASE.replace("INTEGRATOR", integrator).replace("STEP", str(step))
            .replace("DURATION", repr(duration)).replace("FORCES\n", forces).replace("EPOCH", epoch)
            .replace("EPHEMERIS", ephemeris).replace("VELOCITY", velocity))
    case = loads_case(text, "twelve.yaml")
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    return flight


def test_twelve_plugin_on_a_kepler_orbit_with_events():
    """The ``maestro-twelve`` integrator plugin (fixed steps, RK7 start-up) flies three
    revolutions of a lunar ellipse: 60 s steps end 2.4e-4 m from the conic (workbench.astro),
    30 s steps 1.1e-7 m (a factor 2090 for half the step: order 11 here), and the closest
    approaches it records (the approach plugin's located events, each followed by a new
    start-up) fall at the conic's periapsis times within 1e-6 s (measured 6e-8 s between
    the two step sizes)."""
    from workbench.constants import mu_of

    mu = mu_of("moon")
    r0, v0 = np.array([1.9e6, 0.0, 0.0]), np.array([100.0, 1400.0, 700.0])
    el = astro.elements(mu, r0, v0)
    period = astro.period(mu, el)
    errors = []
    for step in (60, 30):
        flight = _twelve_flight("{use: maestro-twelve}", step, 3 * period)
        r, _ = astro.kepler(mu, r0, v0, flight.final_t)
        errors.append(np.linalg.norm(flight.final_y[:3] - r))
        n = 2 * math.pi / period
        want = np.array([((0.0 - el.mean_anomaly) % (2 * math.pi) + 2 * math.pi * k) / n for k in range(3)])
        assert np.abs(flight.event_times("closest-approach") - want).max() < 1e-6
    assert errors[0] < 1e-3 and errors[1] < 1e-6 and errors[0] / errors[1] > 1000, errors


def test_twelve_plugin_through_switch_events():
    """Solar pressure switched off in the lunar umbra (switch events, each a restart of
    the back values): TWELVE with 20 s steps through six umbra crossings in 0.3 days ends
    within 1e-3 m of DOP853 at rtol 1e-12 (measured 7.6e-5 m), the crossings within 1e-4 s
    (measured 4.4e-8 s)."""
    mu_v = 1679.9  # m/s: 4.6 % above the circular speed at 1900 km, an ellipse through the umbra
    kw = dict(forces="    - use: solar-pressure\n", epoch="epoch: 1972-01-01T00:00:00 TDB",
              ephemeris="ephemeris: {use: jpl-de, frame: icrf}",
              velocity=f"[0 m/s, {0.3 * mu_v} m/s, {0.954 * mu_v} m/s]")
    a = _twelve_flight("{use: maestro-twelve}", 20, 0.3 * 86400, **kw)
    b = _twelve_flight("{use: dop853, rtol: 1.0e-12, atol: 1.0e-6}", 20, 0.3 * 86400, **kw)
    assert len(a.event_records("shadow")) == len(b.event_records("shadow")) >= 2
    assert np.abs(a.event_times("shadow") - b.event_times("shadow")).max() < 1e-4
    assert np.linalg.norm(a.final_y[:3] - b.final_y[:3]) < 1e-3


def test_twelve_compute_interval_table_gives_its_exact_step_sequence():
    """MAESTRO's compute-interval table (TCOMP/DELT, TIMEC l. 8314-8385; inventory item 35):
    ['20 s until 610 s', '60 s'] over 1800 s. The step sequence is exact: the RK7 start-up's
    18 half steps of 10 s, 20 s steps to 600 s, one RK7 step of 10 s onto TCOMP = 610 s, a new
    start-up of 18 half steps of 30 s, 60 s steps to 1750 s and the last 50 s to the end; the
    state ends within 1e-3 m of the conic (workbench.astro.kepler)."""
    from workbench.constants import mu_of
    from workbench.kernels.layout import REC_END, REC_STEP

    flight = _twelve_flight("{use: maestro-twelve, compute_intervals: ['20 s until 610 s', '60 s']}", 5, 1800.0,
                            forces="")
    grid = (flight.kind == REC_STEP) | (flight.kind == REC_END)
    t, h = flight.t[grid], flight.h[grid]
    want_h = [10.0] * 18 + [20.0] * 21 + [10.0] + [30.0] * 18 + [60.0] * 10 + [50.0]
    assert np.allclose(h, want_h, rtol=0, atol=1e-9), h
    assert np.allclose(t, np.cumsum(want_h), rtol=0, atol=1e-9)
    r, _ = astro.kepler(mu_of("moon"), [1.9e6, 0.0, 0.0], [100.0, 1400.0, 700.0], flight.final_t)
    assert np.linalg.norm(flight.final_y[:3] - r) < 1e-3


def test_twelve_compute_interval_table_is_checked():
    """A table whose switching times do not increase is refused when the case is read, at
    the integrator's line."""
    from workbench.case import loads_case
    from workbench.errors import CaseError

    table = "['20 s until 1 h', '60 s until 30 min', '5 min']"
    text = (_TWELVE_CASE.replace("INTEGRATOR", f"{{use: maestro-twelve, compute_intervals: {table}}}")
            .replace("STEP", "5").replace("DURATION", "1800.0").replace("FORCES\n", "").replace("EPOCH", "")
            .replace("EPHEMERIS", "").replace("VELOCITY", "[100 m/s, 1400 m/s, 700 m/s]"))
    with pytest.raises(CaseError) as err:
        loads_case(text, "twelve.yaml")
    assert str(err.value).startswith("twelve.yaml:10: model.integrator.compute_intervals: compute_intervals[2]: "
                                     "the switching times must increase")
