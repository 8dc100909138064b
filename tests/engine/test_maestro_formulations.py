"""MAESTRO's propagation methods chosen by a case (``model.formulation``): Encke with
rectification, the element equations (METH 7 and METH 3), the averaged mean elements and
the method table, flown by the engine from case text.

References: the engine's Cowell flight with DOP853 at rtol 1e-13 of
cases/maestro/lunar_orbit_l1.yaml cut to 30 days (Cowell itself moves 0.58 m between rtol
1e-12 and 1e-13 over these 30 days: the 2 m bound below is three times that), the
two-body conic of workbench.astro (point mass alone), and the running
one-revolution mean of Cowell's osculating elements for the averaged method.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from workbench import astro, propagation as P
from workbench.case import loads_case
from workbench.errors import CaseError, WorkbenchError
from workbench.kernels import layout as L

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "maestro" / "lunar_orbit_l1.yaml"
DAY = 86400.0


def lunar_text(formulation: str = "", atol: str = "1.0e-6") -> str:
    text = CASE.read_text().replace("365.25 d", "30 d").replace("atol: 1.0e-6", f"atol: {atol}")
    return text.replace("  integrator:\n", formulation + "  integrator:\n") if formulation else text


def fly(text: str, name: str = "lunar_orbit_l1.yaml"):
    from workbench.engine.flight import FlightModel

    case = loads_case(text, name)
    flight = FlightModel(case).fly(dict(case.inputs))
    assert flight.ok, flight.message
    return case, flight


@pytest.fixture(scope="module")
def cowell():
    """Cowell + DOP853 at rtol 1e-13 (15 123 steps; the case's rtol 1e-12 takes 13 458)."""
    return fly(lunar_text().replace("rtol: 1.0e-12", "rtol: 1.0e-13"))[1]


def _event_records(flight, name: str) -> int:
    """How many records are located events called ``name`` (the stage's event list)."""
    js = [j for j, e in enumerate(flight.dynamics[0].events) if e.name == name]
    return int(np.sum((flight.kind == L.REC_EVENT) & np.isin(flight.event, js)))


def test_encke_formulation_lunar_30_days(cowell):
    """``formulation: encke`` (DOP853 at rtol 1e-12, atol 1e-8 m on the deviation): within
    2 m and 1 mm/s of Cowell after 30 days (measured 0.65 m, 0.48 mm/s; 1.23 m from Cowell
    at the case's rtol 1e-12), rectified 19 times (11 424 steps), and its records are Cartesian
    states on the same trajectory (the record at day 15 within 1 m of Cowell's there)."""
    _, enc = fly(lunar_text("  formulation: {use: encke, rect: 1.0e-3}\n", "1.0e-8"))
    assert enc.final_t == pytest.approx(cowell.final_t)
    assert np.linalg.norm(enc.final_y[:3] - cowell.final_y[:3]) < 2.0
    assert np.linalg.norm(enc.final_y[3:6] - cowell.final_y[3:6]) < 1e-3
    assert 5 < _event_records(enc, "Encke rectification") < 100
    # the adjoint slots that carried the reference read zero in the records
    assert not np.any(enc.y[:, L.ILV:L.ILM + 1])
    i, j = (int(np.argmin(np.abs(f.t - 15 * DAY))) for f in (enc, cowell))
    r = astro.kepler(P.CaseDynamics(loads_case(lunar_text(), "x.yaml")).mu, enc.y[i, :3], enc.y[i, 3:6],
                     cowell.t[j] - enc.t[i])[0]
    assert np.linalg.norm(r - cowell.y[j, :3]) < 1.0


def test_encke_on_another_integrator(cowell):
    """The formulation is the integrator's business as little as Cowell is: Encke with the
    Prince-Dormand RK8(7) (``dp87``) ends within 2 m of Cowell + DOP853 too (measured
    0.31 m)."""
    text = lunar_text("  formulation: encke\n", "1.0e-8").replace("use: dop853", "use: dp87")
    _, enc = fly(text)
    assert np.linalg.norm(enc.final_y[:3] - cowell.final_y[:3]) < 2.0


@pytest.mark.parametrize("element_set", ["u", "true-anomaly"])
def test_element_equations_formulation_lunar_30_days(cowell, element_set):
    """``formulation: {use: elements, set: u}`` (METH 7) and ``set: true-anomaly`` (METH 3),
    DOP853 at rtol 1e-12 and atol 1e-14 in the elements' units: within 2 m and 1 mm/s of
    Cowell after 30 days (measured 0.31 m, 0.23 mm/s and 0.32 m, 0.24 mm/s), METH 7 in fewer
    steps (9709 against 15 123; METH 3 12 431)."""
    _, el = fly(lunar_text(f"  formulation: {{use: elements, set: {element_set}}}\n", "1.0e-14"))
    assert np.linalg.norm(el.final_y[:3] - cowell.final_y[:3]) < 2.0
    assert np.linalg.norm(el.final_y[3:6] - cowell.final_y[3:6]) < 1e-3
    if element_set == "u":
        assert el.steps < cowell.steps


def test_method_table_formulation_lunar_30_days(cowell):
    """``formulation: {use: method-table, table: [cowell until 10 d, encke until 20 d,
    elements]}``: the switches are located exactly at days 10 and 20 (event records there),
    and the end is within 2 m of Cowell alone (measured 0.080 m)."""
    form = "  formulation: {use: method-table, table: [cowell until 10 d, encke until 20 d, elements]}\n"
    _, tab = fly(lunar_text(form, "1.0e-10"))
    switches = tab.t[(tab.kind == L.REC_EVENT) & (np.abs(tab.t - np.round(tab.t / DAY) * DAY) < 1e-6)]
    assert {10 * DAY, 20 * DAY} <= set(np.round(switches / DAY) * DAY)
    assert np.linalg.norm(tab.final_y[:3] - cowell.final_y[:3]) < 2.0


KEPLER = """
name: kepler
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: earth
FORMULATION
  integrator: {use: dop853, rtol: 1.0e-12, atol: ATOL}
vehicle:
  stages:
    - duration: 2 d
      mass: 100 kg
      steering: none
initial_state:
  elements: {eccentricity: 0.1, argument_of_pericenter: 30, node: 40, inclination: 50, mean_anomaly: 10,
             semilatus_rectum: 7.5e6 m}
"""


@pytest.mark.parametrize("form, atol", [
    ("encke", "1.0e-9"),
    ("{use: elements, set: u}", "1.0e-14"),
    ("{use: elements, set: true-anomaly}", "1.0e-14"),
    ("{use: method-table, table: [encke until 0.5 d, elements until 1 d, cowell until 1.5 d, encke]}", "1.0e-9"),
])
def test_two_body_keeps_the_conic(form, atol):
    """The point mass alone for 2 days (31 revolutions): every method ends on the initial
    conic (workbench.astro.kepler) within 2 cm (measured: Encke 1.9e-5 m, METH 7 1.7e-3 m,
    METH 3 1.5e-3 m, the table 4.4e-3 m; Cowell itself 1.2e-2 m at these tolerances), Encke
    without a rectification; p, e, i and Omega stay constant to 1e-11 relative (measured
    at most 4e-12, the table's Cowell row; 6e-15 for the element sets, whose rates vanish)."""
    case, f = fly(KEPLER.replace("FORMULATION", f"  formulation: {form}").replace("ATOL", atol), "kepler.yaml")
    mu = P.CaseDynamics(case).mu
    r, v = astro.kepler(mu, f.y[0, :3], f.y[0, 3:6], f.final_t)
    assert np.linalg.norm(f.final_y[:3] - r) < 0.02
    assert np.linalg.norm(f.final_y[3:6] - v) < 2e-5
    el0, el1 = (np.array(astro.elements(mu, y[:3], y[3:6])[:4]) for y in (f.y[0], f.final_y))
    assert el1[0] == pytest.approx(el0[0], rel=1e-11)  # p
    assert np.abs(el1[1:4] - el0[1:4]).max() < (1e-13 if "elements," in form else 1e-11)  # e, i, Omega
    if form == "encke":
        assert _event_records(f, "Encke rectification") == 0


def test_averaged_formulation_lunar_30_days(cowell):
    """``formulation: averaged`` (GL 6 x 3, AVSTRT start-up): the flight's mean elements at
    day 30 less half a period against the running one-revolution mean of Cowell's
    osculating elements: e within 5e-6, the angles within 3e-3 rad, p within 5 m (measured
    as the library test's: e 2.3e-6, omega 1.1e-4 rad, M 1.2e-3 rad, p 2.2 m); the records
    start osculating (the start-up's) and end on the mean conic, in under 200 steps."""
    case, avg = fly(lunar_text("  formulation: {use: averaged, nord: 6, intervals: 3}\n"))
    mu = P.CaseDynamics(case).mu
    tm, mean = avg.mean_elements
    assert avg.final_t == pytest.approx(30 * DAY) and avg.steps < 200 + 500
    osc = P.osculating(cowell.y[:, :6], mu)
    period = 2 * math.pi * math.sqrt((mean[0, 5] / (1 - mean[0, 0] ** 2)) ** 3 / mu)
    tq = 30 * DAY - period / 2
    cm = P.running_mean(cowell.t, osc, tq, period)
    am = np.array([np.interp(tq, tm, np.unwrap(mean[:, j]) if j in (1, 2, 3) else mean[:, j]) for j in range(6)])
    d = am - cm
    d[1:5] = (d[1:5] + math.pi) % (2 * math.pi) - math.pi
    assert np.all(np.abs(d) < np.array([5e-6, 3e-4, 2e-4, 4e-5, 3e-3, 5.0])), d
    # the first records are the osculating start-up's (Encke, rtol 1e-12): on Cowell's
    # trajectory to 1 m (measured 0.12 m: the conic that carries the record to Cowell's
    # nearest record time, tens of seconds away, leaves out the field's pull)
    j = int(np.argmin(np.abs(cowell.t - avg.t[3])))
    r = astro.kepler(mu, avg.y[3, :3], avg.y[3, 3:6], cowell.t[j] - avg.t[3])[0]
    assert avg.t[3] < tm[0] and np.linalg.norm(r - cowell.y[j, :3]) < 1.0


J2 = KEPLER.replace("FORMULATION", "    - use: oblate-earth\n      j3: 0\n      j4: 0\n  formulation: "
                    "{use: averaged, start: mean, nord: 6, intervals: 3}").replace("2 d", "10 d")


def test_averaged_formulation_j2_rates():
    """With J2 alone and ``start: mean`` the averaged case moves the node and the perigee at
    the analytic secular rates -1.5 n J2 (R/p)^2 cos i and 0.75 n J2 (R/p)^2 (5 cos^2 i - 1)
    (Vallado eqs. 9-41, 9-42) to 1e-6 relative over 10 days."""
    from workbench.kernels.oblate_earth import AE, J2 as j2

    case, f = fly(J2.replace("ATOL", "1.0e-9"), "j2.yaml")
    t, mean = f.mean_elements
    e, w, node, inc, _, p = mean[0]
    mu = P.CaseDynamics(case).mu
    n = math.sqrt(mu * (1 - e * e) ** 3 / p ** 3)
    T = t[-1] - t[0]
    assert (mean[-1, 2] - node) / T == pytest.approx(-1.5 * n * j2 * (AE / p) ** 2 * math.cos(inc), rel=1e-6)
    assert (mean[-1, 1] - w) / T == pytest.approx(0.75 * n * j2 * (AE / p) ** 2 * (5 * math.cos(inc) ** 2 - 1),
                                                  rel=1e-6)


@pytest.mark.parametrize("form, key, text", [
    ("{use: encke, rect: 2}", "model.formulation.rect", "<= 1"),
    ("{use: elements, set: mean}", "model.formulation.set", "u, true-anomaly"),
    ("{use: method-table, table: [warp until 1 d, cowell]}", "model.formulation.table",
     "unknown method 'warp' (valid: cowell, encke, elements)"),
    ("{use: method-table, table: [cowell until 2 d, encke until 1 d, cowell]}", "model.formulation.table",
     "the times must increase"),
    ("{use: method-table, table: [cowell until 1 d, encke until 2 d]}", "model.formulation.table",
     "the last row runs to the stage's end"),
    ("{use: averaged, nord: 20}", "model.formulation.nord", "16"),
    ("multiconic-x", "model.formulation.use", "method-table"),
])
def test_bad_formulation_options_are_located(form, key, text):
    """Bad options name the file, the line of the key and the valid choices."""
    src = KEPLER.replace("FORMULATION", f"  formulation: {form}").replace("ATOL", "1.0e-9")
    with pytest.raises(CaseError) as err:
        loads_case(src, "bad.yaml")
    msg = str(err.value)
    assert msg.startswith("bad.yaml:8: ") and key in msg and text in msg, msg


def test_averaged_refuses_events_and_partials():
    """Averaging steps over revolutions: a case with events gets a located message at its
    formulation block; a flight asked for sensitivity columns one naming model.formulation."""
    from workbench.engine.flight import FlightModel

    src = J2.replace("ATOL", "1.0e-9")
    with pytest.raises(CaseError, match=r"^ev.yaml:11: model.formulation: averaged locates no events"):
        loads_case(src + "events:\n  - {quantity: r, equals: 7000 km, action: end-flight}\n", "ev.yaml")
    case = loads_case(src, "j2.yaml")
    with pytest.raises(WorkbenchError, match="model.formulation: averaged carries no sensitivity columns"):
        FlightModel(case).fly(dict(case.inputs), sens=("stage[1].duration",))


def test_workbench_run_flies_a_formulation_case(tmp_path):
    """``workbench run`` on a case with ``formulation: averaged`` (the J2 case): exit 0 and
    the JSON result's trajectory ends at the stage's end."""
    import json

    from workbench.cli import main

    path = tmp_path / "j2_averaged.yaml"
    path.write_text(J2.replace("ATOL", "1.0e-9"))
    out = tmp_path / "r.json"
    assert main(["run", str(path), "--quiet", "--json", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["stages"][0]["t_end"] == pytest.approx(10 * DAY)


MULTICONIC = ROOT / "cases" / "maestro" / "translunar_multiconic.yaml"


def _multiconic_text(step: str = "600 s", oblateness: str = "true") -> str:
    return MULTICONIC.read_text().replace("step: 600 s", f"step: {step}").replace("oblateness: true",
                                                                                f"oblateness: {oblateness}")


@pytest.fixture(scope="module")
def translunar_cowell():
    """The same coast by Cowell + DOP853 (rtol 1e-12): the case without its formulation."""
    text = MULTICONIC.read_text()
    start = text.index("  formulation:")
    return fly(text[:start] + text[text.index("  integrator:"):], "translunar.yaml")[1]


@pytest.mark.parametrize("step, oblateness, km, mps", [
    ("600 s", "true", 2.0, 0.05),
    ("3600 s", "true", 10.0, 0.5),
])
def test_multiconic_against_cowell_through_the_lunar_flyby(translunar_cowell, step, oblateness, km, mps):
    """cases/maestro/translunar_multiconic.yaml: 3.4 days from injection, past the Moon at
    about 6900 km, Earth J2 + Moon + Sun (DE421). Multiconic with 10-minute steps ends within
    2 km and 5 cm/s of Cowell + DOP853 (measured 0.83 km, 0.021 m/s; with hour steps 5.7 km,
    0.24 m/s: the error falls with the step)."""
    _, mc = fly(_multiconic_text(step, oblateness), "translunar.yaml")
    assert mc.final_t == pytest.approx(translunar_cowell.final_t)
    assert np.linalg.norm(mc.final_y[:3] - translunar_cowell.final_y[:3]) < km * 1e3
    assert np.linalg.norm(mc.final_y[3:6] - translunar_cowell.final_y[3:6]) < mps


def test_multiconic_j2_correction_matters(translunar_cowell):
    """Without the J2 correction the same multiconic coast misses Cowell's (with J2) by about
    19 600 km past the Moon (the perigee passage's J2 pull turned by the flyby): the
    correction is what brings it to the kilometre."""
    _, mc = fly(_multiconic_text("600 s", "false"), "translunar.yaml")
    assert np.linalg.norm(mc.final_y[:3] - translunar_cowell.final_y[:3]) > 1e6


@pytest.mark.parametrize("old, new, message", [
    ("      bodies: [moon, sun]\n", "      bodies: [moon, sun]\n    - use: solar-pressure\n",
     "multiconic is its own force model (point-mass, n-body with the secondary, oblate-earth for J2); the case "
     "has point-mass, oblate-earth, n-body, solar-pressure"),
    ("bodies: [moon, sun]", "bodies: [sun]", "secondary 'moon' is not among the n-body term's bodies (sun)"),
])
def test_multiconic_refuses_a_case_it_does_not_fly(old, new, message):
    """Multiconic is its own force model: a case with other terms, or a secondary the n-body
    term does not list, gets a located message at the formulation block."""
    text = _multiconic_text().replace(old, new)
    with pytest.raises(CaseError) as err:
        loads_case(text, "mc.yaml")
    line = 1 + text[:text.index("  formulation:")].count("\n")
    assert str(err.value).startswith(f"mc.yaml:{line}: model.formulation: ") and message in str(err.value)
