"""n-body perturbations from DE421 and sphere-of-influence origin shifts.

Truth: jplephem's own read of the planets (the acceleration), the physics of a translation
(a flight with origin shifts is the same inertial path as one without), and central
differences of whole flights (the sensitivity columns through an engine switch and a shift).
"""

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.constants import mu_of
from workbench.engine.flight import FlightModel

GEO = """
schema: 1
name: geocentric low thrust through the Earth's sphere of influence
epoch: 2032-04-15T00:00:00 TDB
model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: ecliptic}
  forces:
    - use: point-mass
      body: earth
    - use: n-body
      bodies: [sun, mercury, venus, moon, mars, jupiter, saturn, uranus, neptune, pluto]
      origin_shifts: SHIFTS
  integrator: {use: dp87, rtol: 1.0e-12, atol: 1.0e-12}
vehicle:
  stages:
    - duration: 30 d
      mass: 1000 kg
      isp: 3000 s
      thrust_to_weight: 1.0e-4
      steering: optimal
      coast: true
initial_state:
  position: [-3.26101797e7 m, -4.88758989e8 m, -1.00255808e8 m]
  velocity: [-706.8 m/s, -9703.1 m/s, -1551.6 m/s]
costates:
  lambda_v: [0.2, -0.9, 0.1]
  lambda_r: [2.0e-7, 3.0e-7, -1.0e-7]
  lambda_m: 30
"""


def _model(shifts="true", text=GEO):
    case = loads_case(text.replace("SHIFTS", shifts), "geo.yaml")
    return case, FlightModel(case)


@pytest.fixture(scope="module")
def geo():
    return _model()


def test_the_shift_is_a_translation_of_the_same_inertial_path(geo):
    """Leaving the Earth's sphere of influence (9.25e8 m, Table I) the origin moves to the
    Sun; the flight without shifts integrates the same physics about the Earth. With every
    body of DE421 in the model the two frames' relative motion is the ephemeris's own, and
    the heliocentric end states agree to what the model leaves out of DE421 (relativity,
    asteroids): 1.6 km and 1.2 mm/s over 30 days, measured (with only the Sun and Jupiter
    the Moon's pull on the Earth alone makes it 28 500 km)."""
    case, model = geo
    shifted = model.fly(dict(case.inputs))
    assert shifted.ok and [(a, b) for _, a, b in shifted.shifts] == [("earth", "sun")]
    assert shifted.switches == 1  # an engine switch on the way
    t_shift = shifted.shifts[0][0]
    r_at_shift = np.linalg.norm(shifted.y[np.flatnonzero(shifted.t == t_shift)[0], :3])
    assert r_at_shift == pytest.approx(9.25e8, abs=1.0)  # located on the sphere, m
    _, plain_model = _model("false")
    plain = plain_model.fly(dict(case.inputs))
    earth = model.body_state("earth", "sun", case.inputs["epoch"] + plain.final_t)
    helio = plain.final_y[:6] + earth
    assert shifted.final_center == "sun" and plain.final_center == "earth"
    assert np.linalg.norm(shifted.final_y[:3] - helio[:3]) < 3.0e3  # m
    assert np.linalg.norm(shifted.final_y[3:6] - helio[3:6]) < 3.0e-3  # m/s
    assert shifted.final_mass == pytest.approx(plain.final_mass, abs=1e-9)
    # the costates are not moved by a translation; they differ only by the same model residue
    assert np.allclose(shifted.final_y[7:14], plain.final_y[7:14], rtol=1e-6, atol=0)


def test_sensitivities_through_a_switch_and_an_origin_shift_match_finite_differences(geo):
    """The columns d y_f / d x (costates, initial state, flight time) carried through the
    engine switch (eq. (82)) and the shift's saltation against central differences of whole
    flights (relative step 1e-5): 1e-6 of each column."""
    case, model = geo
    inputs = dict(case.inputs)
    names = ["costate.lambda_v.x", "costate.lambda_r.y", "costate.lambda_m", "initial.z", "stage[1].duration"]
    f = model.fly(inputs, names)
    for j, name in enumerate(names):
        h = 10.0 if name.endswith("duration") else 1e-5 * abs(inputs[name])
        up, dn = dict(inputs), dict(inputs)
        up[name] += h
        dn[name] -= h
        fd = (model.fly(up).final_y - model.fly(dn).final_y)[:14] / (2 * h)
        assert np.abs(f.sens[:14, j] - fd).max() <= 1e-6 * np.abs(fd).max(), name


def test_xmass_scales_the_perturbations():
    """XMASS = 0 is the two-body problem; the acceleration is linear in XMASS."""
    case, model = _model("false")
    sd = model.dynamics[0]
    y = model.initial_state(dict(case.inputs))
    accel = {}
    for xm in (0.0, 0.5, 1.0):
        inputs = dict(case.inputs)
        inputs["forces.n-body.xmass"] = xm
        p = sd.pack(inputs, y)
        d = sd.discrete()
        dy = np.zeros(17)
        sd.module.compiled("rhs")(0.0, y, p, d, 0, dy, np.zeros(sd.module.WORK))
        accel[xm] = dy[3:6] + mu_of("earth") * y[:3] / np.linalg.norm(y[:3]) ** 3  # the perturbation
    u = dy[3:6] * 0  # engine thrust is the same in all three; remove it through the differences
    assert np.allclose(accel[0.5] - accel[0.0], 0.5 * (accel[1.0] - accel[0.0]), rtol=1e-12, atol=1e-20)
    assert np.linalg.norm(accel[1.0] - accel[0.0]) > 0 and not np.any(u)


def test_perturbation_against_an_independent_read_of_de421():
    """Eq. (27)'s second term at a heliocentric point, from jplephem's segment reader and the
    ICRF kept: 1e-9 relative."""
    from jplephem.spk import SPK
    import skyfield_data
    from pathlib import Path

    text = """
schema: 1
name: helio
epoch: 2031-01-01T00:00:00 TDB
model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: sun
    - use: n-body
      bodies: [earth, mars, jupiter]
vehicle:
  stages:
    - duration: 10 d
      mass: 1000 kg
initial_state:
  position: [1.2e11 m, -8.0e10 m, 1.0e9 m]
  velocity: [15000 m/s, 20000 m/s, 100 m/s]
"""
    case = loads_case(text, "helio.yaml")
    model = FlightModel(case)
    sd = model.dynamics[0]
    y = model.initial_state(dict(case.inputs))
    p = sd.pack(dict(case.inputs), y)
    dy = np.zeros(17)
    t = 3.0 * 86400.0
    sd.module.compiled("rhs")(t, y, p, sd.discrete(), 0, dy, np.zeros(sd.module.WORK))
    got = dy[3:6] + mu_of("sun") * y[:3] / np.linalg.norm(y[:3]) ** 3
    kernel = SPK.open(str(Path(skyfield_data.__file__).parent / "data" / "de421.bsp"))
    jd = 2451545.0 + (case.inputs["epoch"] + t) / 86400.0

    def ssb(*chain):
        return sum(kernel[a, b].compute(jd) for a, b in chain) * 1000.0

    sun = ssb((0, 10))
    want = np.zeros(3)
    for name, chain in (("earth", ((0, 3), (3, 399))), ("mars", ((0, 4), (4, 499))), ("jupiter", ((0, 5),))):
        rb = ssb(*chain) - sun
        d = y[:3] - rb
        want -= mu_of(name) * (d / np.linalg.norm(d) ** 3 + rb / np.linalg.norm(rb) ** 3)
    kernel.close()
    # the perturbation is 4e-5 of the Sun's pull it is separated from: 1e-9 relative is the round-off
    assert np.allclose(got, want, rtol=1e-9, atol=0)


def test_the_epoch_column_through_the_perturbations_and_the_shift(geo):
    """d y_f / d epoch integrated (the n-body terms' explicit epoch derivatives in the
    variational equations, the planets under the sphere-of-influence event and the shift's
    map) against central differences of whole flights over 10 s of epoch: 1e-6 of the column."""
    case, model = geo
    inputs = dict(case.inputs)
    f = model.fly(inputs, ["epoch"])
    h = 10.0
    up, dn = dict(inputs), dict(inputs)
    up["epoch"] += h
    dn["epoch"] -= h
    fd = (model.fly(up).final_y - model.fly(dn).final_y)[:14] / (2 * h)
    assert np.abs(f.sens[:14, 0] - fd).max() <= 1e-6 * np.abs(fd).max()
