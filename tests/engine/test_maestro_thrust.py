"""MAESTRO's tabular and impulsive engines (the ``tabular-thrust`` and ``impulsive-thrust``
force terms; MOTORS/TABINT, CR-132910 l. 5132-5168, 8051-8099).

Oracles: the rocket equation and its integral for a constant-flow burn in free space
(v = c ln(m0/m), x = c [t + (m/q) ln(m/m0)]), the trapezoidal integral of the flow table
(exact for its linear pieces) and scipy's quad of F/m for a ramped table, scipy's DOP853 on
the same equations written here independently, the two-body conic of workbench.astro
before and after an impulse, and central differences of whole flights for the
sensitivity columns."""

import math

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from workbench import astro
from workbench.case import loads_case
from workbench.engine.flight import FlightModel
from workbench.errors import CaseError
from workbench.kernels.layout import REC_EVENT, REC_START
from workbench.registry import default_registry

MU = 3.986004418e14  # the point-mass Earth of the cases below (its header mu is read back)
CASE = """
name: thrust
model:
  dimensions: 3
  forces:
    - use: point-mass
      body: earth
ENGINE
  integrator: {use: dop853, rtol: 1.0e-12, atol: 1.0e-9}
vehicle:
  stages:
    - duration: DURATION
      mass: 1000 kg
      steering: none
initial_state:
  position: [R0]
  velocity: [V0]
"""


def _case(engine, duration="400 s", r0="1.0e12 m, 0 m, 0 m", v0="0 m/s, 0 m/s, 0 m/s", name="thrust.yaml"):
    text = (CASE.replace("ENGINE", engine).replace("DURATION", duration).replace("R0", r0).replace("V0", v0))
    return loads_case(text, name)


def _fly(case, sens=()):
    model = FlightModel(case, default_registry())
    return model, model.fly(dict(case.inputs), sens)


def _table(tmp_path, rows):
    path = tmp_path / "thrust.txt"
    path.write_text("# time_s thrust_N flow_kg_s\n" + "".join(f"{t} {f} {w}\n" for t, f, w in rows))
    return path


def test_constant_flow_burn_is_the_rocket_equation(tmp_path):
    """1000 N at 0.5 kg/s (c = 2000 m/s) for 200 s from ignition at 50 s, 1000 kg, 1e9 km
    from the Earth (its pull, 4e-10 m/s^2, is along x; the burn along y): the mass is
    m0 - q t_b within 1e-9 kg (measured 1.1e-13), the speed c ln(m0/m1) within 1e-8 m/s
    (1.6e-12) and the distance c [t_b + (m1/q) ln(m1/m0)] + v t_coast within 1e-6 m
    (2.5e-9); ignition and burnout are located events at 50 and 250 s (to 1e-9 s)."""
    path = _table(tmp_path, [(0, 1000, 0.5), (200, 1000, 0.5)])
    case = _case(f"    - use: tabular-thrust\n      table: {path}\n      ignition: 50 s\n"
                 "      attitude_x: 0\n      attitude_y: 1")
    _, fl = _fly(case)
    assert fl.ok, fl.message
    m0, q, c, tb = 1000.0, 0.5, 2000.0, 200.0
    m1 = m0 - q * tb
    y = fl.y[-1]
    assert abs(y[6] - m1) < 1e-9
    assert abs(y[4] - c * math.log(m0 / m1)) < 1e-8
    assert abs(y[1] - (c * (tb + (m1 / q) * math.log(m1 / m0)) + c * math.log(m0 / m1) * 150.0)) < 1e-6
    assert np.allclose(fl.t[fl.kind == REC_EVENT], [50.0, 250.0], rtol=0, atol=1e-9)


RAMP = [(0.0, 400.0, 0.1), (30.0, 900.0, 0.35), (100.0, 600.0, 0.3), (160.0, 0.0, 0.05)]


def _ramp(t):
    ts, fs, ws = (np.array(c) for c in zip(*RAMP))
    return np.interp(t, ts, fs), np.interp(t, ts, ws)


def test_ramped_table_mass_and_speed(tmp_path):
    """A table of four points (thrust and flow ramps), ignition at 10 s, free space: the
    final mass is m0 minus the trapezoidal integral of the flow table within 1e-9 kg
    (TABINT, l. 8085-8099), the speed the integral of F/m (scipy quad, m(t) = m0 - integral
    of w) within 1e-8 m/s, and every knot is a located event (10, 40, 110, 170 s)."""
    path = _table(tmp_path, RAMP)
    case = _case(f"    - use: tabular-thrust\n      table: {path}\n      ignition: 10 s\n"
                 "      attitude_x: 0\n      attitude_y: 0.6\n      attitude_z: 0.8", duration="200 s")
    _, fl = _fly(case)
    assert fl.ok, fl.message
    ts = np.array([r[0] for r in RAMP])
    ws = np.array([r[2] for r in RAMP])
    burned = float(np.sum(0.5 * (ws[1:] + ws[:-1]) * np.diff(ts)))
    assert abs(fl.y[-1, 6] - (1000.0 - burned)) < 1e-9

    def mass(s):
        return 1000.0 - quad(lambda x: _ramp(x)[1], 0.0, s, points=ts[1:-1], epsabs=1e-13)[0]

    dv = quad(lambda s: _ramp(s)[0] / mass(s), 0.0, 160.0, points=ts[1:-1], epsabs=1e-12)[0]
    v = fl.y[-1, 3:6]
    assert abs(np.linalg.norm(v) - dv) < 1e-8
    # along the attitude but for the Earth's pull along x (4e-10 m/s^2 for 200 s: 8e-8 m/s)
    assert np.allclose(v / np.linalg.norm(v), [0.0, 0.6, 0.8], rtol=0, atol=2e-9)
    assert np.allclose(fl.t[fl.kind == REC_EVENT], 10.0 + ts, rtol=0, atol=1e-9)


def test_anti_velocity_burn_in_orbit_against_scipy(tmp_path):
    """A retro burn along -V in a low Earth orbit (the ramped table, 1500 s flight):
    the flight against scipy's DOP853 (rtol 1e-12, integrated piece by piece between the
    knots) on r'' = -mu r/r^3 - F(t)/m v/|v|, m' = -w(t): within 1e-3 m and 1e-6 kg
    (measured 7.7e-6 m, 3.7e-8 kg)."""
    path = _table(tmp_path, RAMP)
    case = _case(f"    - use: tabular-thrust\n      table: {path}\n      ignition: 300 s\n"
                 "      direction: anti-velocity", duration="1500 s", r0="7.0e6 m, 0 m, 0 m",
                 v0="0 m/s, 7.3e3 m/s, 1.2e3 m/s")
    _, fl = _fly(case)
    assert fl.ok, fl.message
    mu = fl.params[0][0]

    def rhs(t, s):
        r, v, m = s[:3], s[3:6], s[6]
        f, w = _ramp(t - 300.0) if 300.0 <= t <= 460.0 else (0.0, 0.0)
        a = -mu * r / np.linalg.norm(r) ** 3 - f / m * v / np.linalg.norm(v)
        return np.concatenate([v, a, [-w]])

    s = np.array([7.0e6, 0, 0, 0, 7.3e3, 1.2e3, 1000.0])
    edges = [0.0] + list(300.0 + np.array([r[0] for r in RAMP])) + [1500.0]
    for a, b in zip(edges[:-1], edges[1:]):
        s = solve_ivp(rhs, (a, b), s, method="DOP853", rtol=1e-12, atol=1e-9).y[:, -1]
    y = fl.y[-1]
    print("retro burn vs scipy:", np.linalg.norm(y[:3] - s[:3]), abs(y[6] - s[6]))
    assert np.linalg.norm(y[:3] - s[:3]) < 1e-3 and abs(y[6] - s[6]) < 1e-6


IMPULSE = ("    - use: impulsive-thrust\n      time: 1000 s\n      delta_v: 100 m/s\n      isp: 300 s\n"
           "      direction: DIRECTION")


@pytest.mark.parametrize("direction", ["velocity", "fixed"])
def test_impulse_is_the_conic_before_and_after(direction):
    """A 100 m/s impulse at 1000 s in an Earth orbit (Isp 300 s): the final state is the
    conic to the impulse, the velocity plus 100 m/s along V (or the attitude x), the conic
    on, within 1e-3 m and 1e-6 m/s (measured 5.7e-5 m, 5.5e-8 m/s); the mass is m0
    exp(-dv/(g0 Isp)) to 1e-9 kg; the flight records the state before (the event) and after
    (the restart) at the impulse's time."""
    case = _case(IMPULSE.replace("DIRECTION", direction), duration="6000 s", r0="7.0e6 m, 0 m, 0 m",
                 v0="0 m/s, 7.5e3 m/s, 1.0e3 m/s")
    _, fl = _fly(case)
    assert fl.ok, fl.message
    mu = fl.params[0][0]
    r, v = astro.kepler(mu, [7e6, 0, 0], [0, 7.5e3, 1e3], 1000.0)
    e = v / np.linalg.norm(v) if direction == "velocity" else np.array([1.0, 0.0, 0.0])
    r3, v3 = astro.kepler(mu, r, v + 100.0 * e, 5000.0)
    y = fl.y[-1]
    assert np.linalg.norm(y[:3] - r3) < 1e-3 and np.linalg.norm(y[3:6] - v3) < 1e-6
    assert abs(y[6] - 1000.0 * math.exp(-100.0 / (9.80665 * 300.0))) < 1e-9
    i = int(np.flatnonzero(fl.kind == REC_EVENT)[0])
    assert fl.kind[i + 1] == REC_START and abs(fl.t[i] - 1000.0) < 1e-9 and fl.t[i + 1] == fl.t[i]
    assert np.allclose(fl.y[i + 1, 3:6] - fl.y[i, 3:6], 100.0 * e, rtol=0, atol=1e-9)


@pytest.mark.parametrize("engine", ["impulse", "table"])
def test_sensitivity_columns_through_the_engines(engine, tmp_path):
    """d y_final / d (initial vy, initial m) carried through the impulse's jump (along V) and
    the table's knots against central differences of whole flights (steps 1e-3 m/s and
    1e-3 kg): within 1e-5 relative to the column's largest entry (measured: impulse 1.2e-9
    and 2.0e-11, table 5.6e-10 and 2.1e-8)."""
    if engine == "impulse":
        eng = IMPULSE.replace("DIRECTION", "velocity")
    else:
        eng = (f"    - use: tabular-thrust\n      table: {_table(tmp_path, RAMP)}\n      ignition: 300 s\n"
               "      direction: velocity")
    case = _case(eng, duration="2000 s", r0="7.0e6 m, 0 m, 0 m", v0="0 m/s, 7.5e3 m/s, 1.0e3 m/s")
    model, fl = _fly(case, sens=("initial.vy", "stage[1].mass"))
    assert fl.ok, fl.message
    for j, (name, h) in enumerate((("initial.vy", 1e-3), ("stage[1].mass", 1e-3))):
        inputs = dict(case.inputs)
        x0 = inputs[name]
        inputs[name] = x0 + h
        yp = model.fly(inputs).y[-1, :7]
        inputs[name] = x0 - h
        ym = model.fly(inputs).y[-1, :7]
        fd = (yp - ym) / (2 * h)
        col = fl.sens[:7, j]
        assert np.abs(col - fd).max() < 1e-5 * np.abs(fd).max(), (name, col, fd)


def test_bad_tables_and_options(tmp_path):
    """A bad table names its file and line; a missing table or time, or an impulse at the
    start, is a case error."""
    bad = tmp_path / "bad.txt"
    bad.write_text("0 100 0.1\n10 100\n")
    with pytest.raises(CaseError, match=r"bad.txt:2: expected 'time_s thrust_N flow_kg_s'"):
        _case(f"    - use: tabular-thrust\n      table: {bad}")
    bad.write_text("0 100 0.1\n0 100 0.1\n")
    with pytest.raises(CaseError, match=r"bad.txt:2: times must increase"):
        _case(f"    - use: tabular-thrust\n      table: {bad}")
    with pytest.raises(CaseError, match="table"):
        _case("    - use: tabular-thrust")
    with pytest.raises(CaseError, match="time"):
        _case("    - use: impulsive-thrust\n      delta_v: 10 m/s")
    with pytest.raises(CaseError, match=r"time: the impulse must come after the flight's start"):
        _case("    - use: impulsive-thrust\n      time: 0 s\n      delta_v: 10 m/s")


def test_a_relative_table_is_the_case_files_folder_s(tmp_path, monkeypatch):
    """A table named by a relative path is read from the case file's folder, wherever the
    case is run from; the flight burns the table's fuel (200 s at 0.5 kg/s: 100 kg, to
    1e-9 kg). A table that is not there is a case error at the option's line, naming the path
    looked at and where a relative path is taken from."""
    from workbench.case import load_case

    folder = tmp_path / "studies" / "burn"
    folder.mkdir(parents=True)
    (folder / "tables").mkdir()
    _table(folder / "tables", [(0, 1000, 0.5), (200, 1000, 0.5)])
    text = CASE.replace("ENGINE", "    - use: tabular-thrust\n      table: tables/thrust.txt\n"
                                  "      attitude_x: 0\n      attitude_y: 1")
    text = text.replace("DURATION", "400 s").replace("R0", "1.0e12 m, 0 m, 0 m").replace("V0", "0 m/s, 0 m/s, 0 m/s")
    (folder / "case.yaml").write_text(text)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    case = load_case(folder / "case.yaml")
    table = case.forces[-1].options["table"]
    assert table == str((folder / "tables" / "thrust.txt").resolve())
    _, fl = _fly(case)
    assert abs(fl.y[-1, 6] - 900.0) < 1e-9

    (folder / "tables" / "thrust.txt").unlink()
    line = text.splitlines().index("      table: tables/thrust.txt") + 1
    with pytest.raises(CaseError) as err:
        load_case(folder / "case.yaml")
    msg = str(err.value)
    assert f"case.yaml:{line}:" in msg and "table" in msg and "no such file" in msg
    assert str(folder / "tables" / "thrust.txt") in msg and "case file's folder" in msg
