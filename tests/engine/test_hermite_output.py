"""Hermite interpolation on back values (MAESTRO's INTERP, CR-132910 l. 3863-3954;
workbench.interpolation): states between a flight's records.

Oracles: the two-body conic of workbench.astro (exact), the integrated states of the same
flight where the integrator was made to stop (print records of output.interval, left out
of the interpolation's nodes), polynomials that the confluent Hermite polynomial must
reproduce exactly, and the conic on either side of an impulse."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from workbench import astro, interpolation as I
from workbench.kernels import hermite as H
from workbench.kernels.layout import REC_PRINT

sys.path.insert(0, str(Path(__file__).parent))
import test_maestro_thrust as T  # noqa: E402  (the cases of the engine tests)

R0, V0 = [7.0e6, 0.0, 0.0], [0.0, 7.5e3, 1.0e3]


def _kepler_case(duration="20000 s", output=""):
    text = (T.CASE.replace("ENGINE\n", "").replace("DURATION", duration).replace("R0", "7.0e6 m, 0 m, 0 m")
            .replace("V0", "0 m/s, 7.5e3 m/s, 1.0e3 m/s").replace("rtol: 1.0e-12, atol: 1.0e-9",
                                                                  "rtol: 1.0e-13, atol: 1.0e-10"))
    return T.loads_case(text + output, "kepler.yaml")


def test_confluent_hermite_is_exact_on_polynomials():
    """m nodes (about evenly spaced, as integration steps are) with value, first and second
    derivative: exact to 1e-9 relative between the nodes for a random polynomial of degree
    3m - 1, the derivative too."""
    rng = np.random.default_rng(3)
    for m in (2, 3, 5):
        deg = 3 * m - 1
        c = rng.normal(size=deg + 1)
        poly = np.polynomial.Polynomial(c)
        nodes = np.linspace(-1, 1, m) + rng.uniform(-0.2, 0.2, m) / m
        vals = np.array([[poly(x), poly.deriv(1)(x), poly.deriv(2)(x)] for x in nodes])
        r = np.repeat(vals[:, :1], 3, axis=1)
        v = np.repeat(vals[:, 1:2], 3, axis=1)
        a = np.repeat(vals[:, 2:3], 3, axis=1)
        out = np.empty(6)
        for x in np.linspace(nodes[0], nodes[-1], 17):
            H.position_velocity(x, nodes, r, v, a, out)
            scale = np.abs(c).sum()
            assert abs(out[0] - poly(x)) < 1e-9 * scale and abs(out[3] - poly.deriv(1)(x)) < 1e-9 * scale * deg


def test_kepler_arc_against_the_conic():
    """A low Earth orbit (e = 0.16, 20 000 s, DOP853 rtol 1e-13: 207 records, steps of
    about 100 s): at 400 random times the two-point (quintic) interpolant is within 5e-4 m
    and 2e-5 m/s of the conic (measured 2.4e-4 m, 8.6e-6 m/s), three to five points within
    2e-5 m and 2e-8 m/s (1.03e-5 m, 1.07e-8 m/s: the integration's own error at the
    records is 1.02e-5 m)."""
    case = _kepler_case()
    _, fl = T._fly(case)
    mu = fl.params[0][0]
    ts = np.sort(np.random.default_rng(1).uniform(0.0, 20000.0, 400))
    r, v = astro.kepler(mu, R0, V0, ts)
    rr, _ = astro.kepler(mu, R0, V0, fl.t)
    assert np.linalg.norm(fl.y[:, :3] - rr, axis=1).max() < 1.5e-5
    for points, dr, dv in ((2, 5e-4, 2e-5), (3, 2e-5, 2e-8), (5, 2e-5, 2e-8)):
        s = I.states(fl, ts, points)
        assert np.linalg.norm(s[:, :3] - r, axis=1).max() < dr, points
        assert np.linalg.norm(s[:, 3:] - v, axis=1).max() < dv, points
    # at a record the interpolant is the record
    s = I.states(fl, fl.t[5:9], 3)
    assert np.abs(s - fl.y[5:9, :6]).max() < 1e-6


def test_against_the_integrated_states_at_print_times():
    """The same orbit flown with output.interval 250 s: the integrator stops at every print
    time; interpolating on the other records only (so across up to two steps), the print
    states come back within 5e-3 m (two points; measured 2.5e-3 m) and 5e-7 m (three
    points; measured 1.1e-7 m)."""
    case = _kepler_case(output="output:\n  interval: 250 s\n")
    _, fl = T._fly(case)
    printed = np.asarray(fl.kind) == REC_PRINT
    assert printed.sum() > 50
    for points, dr in ((2, 5e-3), (3, 5e-7)):
        s = I.states(fl, fl.t[printed], points, exclude=printed)
        err = np.linalg.norm(s[:, :3] - fl.y[printed, :3], axis=1).max()
        print(f"{points} points: {err:.3g} m")
        assert err < dr, points


def test_lunar_orbit_against_print_records():
    """The lunar case (L1 field, Earth and Sun from DE421), 1 day printed every 600 s:
    three points within 5e-4 m of the integrated print states (measured 1.4e-4 m over 143
    prints; the nodes left are up to two steps apart, about 6 minutes of a 2.3-hour orbit)."""
    case_file = Path(__file__).resolve().parents[2] / "cases" / "maestro" / "lunar_orbit_l1.yaml"
    text = case_file.read_text().replace("365.25 d", "1 d").replace("interval: 1 d", "interval: 600 s")
    case = T.loads_case(text, case_file.name)
    _, fl = T._fly(case)
    printed = np.asarray(fl.kind) == REC_PRINT
    s = I.states(fl, fl.t[printed], 3, exclude=printed)
    err = np.linalg.norm(s[:, :3] - fl.y[printed, :3], axis=1).max()
    print(f"lunar orbit, 3 points: {err:.3g} m over {printed.sum()} prints")
    assert err < 5e-4


def test_no_interpolation_across_an_impulse():
    """Around the impulse of the engine tests (100 m/s at 1000 s): the states just before
    and just after it are the conics before and after the jump within 1e-3 m and 1e-6 m/s
    (the nodes stop at the impulse; across it the error would be about 0.1 m per second
    from it)."""
    case = T._case(T.IMPULSE.replace("DIRECTION", "velocity"), duration="3000 s", r0="7.0e6 m, 0 m, 0 m",
                   v0="0 m/s, 7.5e3 m/s, 1.0e3 m/s")
    _, fl = T._fly(case)
    mu = fl.params[0][0]
    before = np.array([990.0, 999.0, 999.999])
    after = np.array([1000.001, 1001.0, 1010.0])
    rb, vb = astro.kepler(mu, R0, V0, before)
    r1, v1 = astro.kepler(mu, R0, V0, 1000.0)
    ra, va = astro.kepler(mu, r1, v1 + 100.0 * v1 / np.linalg.norm(v1), after - 1000.0)
    for ts, r, v in ((before, rb, vb), (after, ra, va)):
        s = I.states(fl, ts, 3)
        assert np.linalg.norm(s[:, :3] - r, axis=1).max() < 1e-3
        assert np.linalg.norm(s[:, 3:] - v, axis=1).max() < 1e-6
    with pytest.raises(ValueError, match="points"):
        I.states(fl, before, 11)
    assert np.all(np.isnan(I.states(fl, [-1.0, 4000.0], 3)))
    assert math.isnan(I.states(fl, 5000.0)[0])
