"""MAESTRO's force models as plugins: spherical harmonics (lunar L1, JPL 15x8, Mars 1971, a
user field), the Earth's J2-J4, solar radiation pressure with the umbra, tabulated drag.

References: the potential's own gradient by central differences (every gravity field),
SPNM's Legendre recursion with the inventory's correction (the printed one fails), the
manual's solar-pressure constant 1.473e-11 km/s^2 at 1 AU for the defaults (inventory
sec. 7.3), MAESTRO's log-log interpolation formula (l. 1790-1800), and flights whose
events land on the shadow and table boundaries.
"""

import math

import numpy as np
import pytest

from dyn_helpers import Stage
from workbench import gravity_fields as gf
from workbench.kernels import harmonics as H
from workbench.kernels.oblate_earth import AE, J2, J3, J4

POINTS = [np.array(x) for x in ([1.9e6, 3.0e5, 4.0e5], [-1.2e6, 1.4e6, -9.0e5], [2.0e5, -1.0e5, 1.85e6],
                                [1.0e3, 2.0e3, -1.95e6], [3.0e6, 2.5e6, 1.0e6])]


def _user_field(tmp_path):
    rng = np.random.default_rng(7)
    lines = ["# a random 16 x 16 field, unnormalized, scaled like a lunar one"]
    for n in range(2, 17):
        for m in range(n + 1):
            scale = 1e-4 / n ** 2 / math.factorial(min(m, 8))
            lines.append(f"{n} {m} {rng.normal() * scale:.6e} {0.0 if m == 0 else rng.normal() * scale:.6e}")
    f = tmp_path / "field.txt"
    f.write_text("\n".join(lines) + "\n")
    return gf.read_field(f)


def _fields(tmp_path):
    return list(gf.FIELDS.values()) + [_user_field(tmp_path)]


def test_every_field_gradient_equals_differences_of_its_potential(tmp_path):
    """a = grad U: five-point central differences of U with a step of 1e-4 r (truncation
    ~ (n h/r)^4 ~ 5e-12 at degree 15, rounding ~ eps U/h ~ 3e-12 of a) match the compiled
    acceleration to 1e-9 of its size at every test point (lunar L1 and JPL 15x8 about the Moon, Mars 1971 about Mars,
    a random 16 x 16 user field)."""
    for f in _fields(tmp_path):
        p = np.array(f.packed())
        N = f.degree
        for x in POINTS:
            x = x * (f.radius / gf.MOON_RADIUS)
            a = np.array(H.acceleration(*x, f.gm, f.radius, 1, N, N, p, 0))
            g = np.empty(3)
            h = 1e-4 * np.linalg.norm(x)

            def U(xx):
                return H.potential(*xx, f.gm, f.radius, 1, N, N, p, 0)

            for j in range(3):
                e = np.zeros(3)
                e[j] = h
                g[j] = (-U(x + 2 * e) + 8 * U(x + e) - 8 * U(x - e) + U(x - 2 * e)) / (12.0 * h)
            assert np.abs(a - g).max() < 1e-9 * np.abs(a).max(), (f.name, a, g)
            J = np.zeros((3, 3))
            H.add_jacobian(*x, f.gm, f.radius, 1, N, N, p, 0, J)
            assert np.abs(J - J.T).max() < 1e-12 * np.abs(J).max()  # a Hessian of U
            assert abs(np.trace(J)) < 1e-9 * np.abs(J).max()  # Laplace's equation outside the body


def test_potential_against_spnm_legendre_functions():
    """U from the solid harmonics equals FIELD2's series (l. 3467) summed with SPNM's
    P_n^m(sin beta) and the corrected recursion (2n - 1) (to 1e-12 relative); with the
    printed (2m - 1) it is off by 7 % of the field's potential at the first point (by 0.056 %
    at the near-polar third, where the tesserals are small)."""
    f = gf.FIELDS["jpl-15x8"]
    p = np.array(f.packed())
    errors = []
    for x in POINTS:
        r = np.linalg.norm(x)
        sb, lam = x[2] / r, math.atan2(x[1], x[0])
        for printed in (False, True):
            P = gf.legendre_spnm(sb, 15, printed=printed)
            u = sum((f.radius / r) ** n * P[n, m] * (f.C[n, m] * math.cos(m * lam) + f.S[n, m] * math.sin(m * lam))
                    for n in range(1, 16) for m in range(n + 1)) * f.gm / r
            want = H.potential(*x, f.gm, f.radius, 1, 15, 15, p, 0)
            if printed:
                errors.append(abs(u - want) / abs(want))
            else:
                assert u == pytest.approx(want, rel=1e-12)
    assert errors[0] > 0.05 and min(errors) > 5e-4, errors


def test_oblate_earth_is_the_zonal_field():
    """The oblate-earth term (J2-J4, the NBODY plugin the MAESTRO cases reuse) equals the
    spherical-harmonic kernel with C_n0 = -J_n (the OBLE check of inventory 8 E19; MAESTRO's
    printed J2 x-term sign is wrong, l. 6106) to 1e-12 of its size."""
    from wb_builtin.forces import oblate

    mu = 3.986004418e14
    N = 4
    C = np.zeros((N + 1, N + 1))
    C[2, 0], C[3, 0], C[4, 0] = -J2, -J3, -J4
    p = np.concatenate([C.ravel(), np.zeros((N + 1) ** 2)])
    q = np.zeros(40)
    q[0] = mu
    q[8:12] = AE, J2, J3, J4
    for x in ([7.0e6, 1.0e6, 2.0e6], [-3.0e6, 5.0e6, -4.5e6], [1.0e5, 2.0e5, 6.9e6]):
        y = np.zeros(17)
        y[:3] = x
        a = np.array(oblate.acceleration(0.0, y, (0.0, 0.0, 0.0), q, 8, np.zeros(2, np.int64), 0))
        b = np.array(H.acceleration(*x, mu, AE, 2, N, N, p, 0))
        assert np.abs(a - b).max() < 1e-12 * np.abs(b).max()


LUNAR = """
name: lunar
epoch: 1972-01-01T00:00:00 TDB
model:
  dimensions: 3
  ephemeris: {use: jpl-de, frame: icrf}
  forces:
    - use: point-mass
      body: moon
FORCES
vehicle:
  stages:
    - duration: 1 d
      mass: 331.4 kg
      steering: none
initial_state:
  position: [1.9e6 m, 3.0e5 m, 4.0e5 m]
  velocity: [-100 m/s, 1500 m/s, 400 m/s]
"""


def _stage(forces, text=LUNAR, state=None):
    return Stage(text.replace("FORCES\n", forces), state)


def _term(stage, label):
    return next(pl for pl in stage.sd.structure.forces if pl.c.label == label)


@pytest.mark.parametrize("field", ["lunar-l1", "jpl-15x8"])
def test_plugin_turns_the_field_into_the_integration_frame(field):
    """The plugin's acceleration is Q^T a_bf(Q R) with Q = M50LEQ(t) ICRF->EME1950, and its
    Jacobian equals central differences of its acceleration (1e-6 relative)."""
    from workbench import frames

    st = _stage(f"    - use: spherical-harmonics\n      field: {field}\n")
    pl = _term(st, "forces.spherical-harmonics")
    k = pl.c.kernels
    f = gf.FIELDS[field]
    for t in (0.0, 43200.0):
        Q = frames.moon_fixed(frames.mjd_from_tdb_seconds(st.case.inputs["epoch"] + t)) @ frames.ICRF_TO_EME1950
        a = np.array(k.acceleration(t, st.y, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))
        ab = H.acceleration(*(Q @ st.y[:3]), st.p[0], f.radius, 1, f.degree, f.degree, np.array(f.packed()), 0)
        assert np.abs(a - Q.T @ np.array(ab)).max() < 1e-13 * np.abs(a).max()
        J = np.zeros((3, 10))
        k.jacobian(t, st.y, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od, J)
        for j in range(3):
            yp, ym = st.y.copy(), st.y.copy()
            yp[j] += 10.0
            ym[j] -= 10.0
            col = (np.array(k.acceleration(t, yp, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))
                   - np.array(k.acceleration(t, ym, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))) / 20.0
            assert np.abs(J[:, j] - col).max() < 1e-6 * np.abs(J[:, :3]).max()


def test_user_field_file_errors(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("2 0 -2e-4 0\n17 0 1e-6 0\n")
    with pytest.raises(gf.FieldFileError, match=r"bad.txt:2: degree and order"):
        gf.read_field(bad)
    bad.write_text("2 x\n")
    with pytest.raises(gf.FieldFileError, match=r"bad.txt:1: expected 'n m C S'"):
        gf.read_field(bad)


def test_solar_pressure_constant_at_one_au():
    """MAESTRO's defaults (SOLARA 13560 cm^2, SPRESS 4.5e-5 dyn/cm^2, REFLK 0.2, W 331.4 kg):
    1.4730e-11 km/s^2 at 1 AU (inventory sec. 7.3, l. 1454, 7537-7542); inverse square."""
    st = _stage("    - use: solar-pressure\n      umbra: false\n")
    pl = _term(st, "forces.solar-pressure")
    k = pl.c.kernels
    from wb_builtin.forces.solar_pressure import AU_MAESTRO, _sun

    s = np.array(_sun(0.0, st.p, pl.o))
    for dist, want in ((AU_MAESTRO, 1.4730e-11), (0.5 * AU_MAESTRO, 4 * 1.4730e-11)):
        y = st.y.copy()
        y[:3] = s + dist * np.array([0.6, 0.0, 0.8])  # the vehicle 1 AU (0.5 AU) from the Sun
        a = np.array(k.acceleration(0.0, y, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))
        assert np.linalg.norm(a) / 1e3 == pytest.approx(want, rel=2e-5)
        assert a / np.linalg.norm(a) == pytest.approx([0.6, 0.0, 0.8], abs=1e-12)  # away from the Sun
        J = np.zeros((3, 10))
        k.jacobian(0.0, y, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od, J)
        yp = y.copy()
        yp[6] *= 1 + 1e-6
        col = (np.array(k.acceleration(0.0, yp, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od)) - a) / (y[6] * 1e-6)
        assert J[:, 6] == pytest.approx(col, rel=1e-5)


def test_solar_pressure_umbra_event_in_a_flight():
    """A polar orbit of 1900 km about the Moon passes the lunar umbra: the flight's switch
    events land where the shadow function is zero (within 1e-3 m), in pairs (entry, exit),
    and the pressure is zero at a record between them and on outside."""
    from wb_builtin.forces.solar_pressure import shadow
    from workbench.engine.flight import FlightModel

    mu = 4.9028e12
    r = 1.9e6
    v = math.sqrt(mu / r)
    text = LUNAR.replace("1 d", "0.3 d").replace("[1.9e6 m, 3.0e5 m, 4.0e5 m]", f"[{r} m, 0 m, 0 m]")
    text = text.replace("[-100 m/s, 1500 m/s, 400 m/s]", f"[0 m/s, {v * 0.3} m/s, {v * 0.954} m/s]")
    st = _stage("    - use: solar-pressure\n", text)
    pl = _term(st, "forces.solar-pressure")
    flight = FlightModel(st.case).fly(dict(st.case.inputs))
    assert flight.ok, flight.message
    rec = flight.event_records("shadow")
    assert len(rec) >= 2 and len(rec) % 2 == 0, flight.t[rec]
    for i in rec:
        assert abs(shadow(float(flight.t[i]), np.ascontiguousarray(flight.y[i]), flight.params_at(i), pl.o, 0)) < 1e-3
    k = pl.c.kernels
    mid = int(np.flatnonzero((flight.t > flight.t[rec[0]]) & (flight.t < flight.t[rec[1]]))[0])
    for i, lit in ((mid, False), (0, True)):
        a = k.acceleration(float(flight.t[i]), np.ascontiguousarray(flight.y[i]), (0.0, 0.0, 0.0),
                           flight.params_at(i), pl.o, np.ascontiguousarray(flight.d[i]), pl.od)
        assert (np.linalg.norm(a) > 0) == lit


def test_drag_table_interpolation_and_units():
    """MAESTRO's ATMO: the tabulated densities at the nodes, log-log between them
    (rho = exp[ln rho_k-1 + s (ln h - ln h_k-1)]), zero above the table; DRAG's magnitude
    (1/2) rho V^2 B with B = 0.03 m^2/kg; the Jacobian against central differences."""
    from wb_builtin.forces.tabulated_drag import DEFAULT_ALTITUDES, default_table, density

    text = LUNAR.replace("body: moon", "body: earth").replace("[1.9e6 m, 3.0e5 m, 4.0e5 m]", "[6.678e6 m, 0 m, 0 m]")
    text = text.replace("[-100 m/s, 1500 m/s, 400 m/s]", "[10 m/s, 7700 m/s, 100 m/s]")
    st = _stage("    - use: tabulated-drag\n      omega: 7.2921e-5\n", text)
    pl = _term(st, "forces.tabulated-drag")
    hs, rs = default_table()
    for k in range(1, len(hs)):
        assert density(hs[k], k, st.p, pl.o)[0] == pytest.approx(rs[k], rel=1e-12)
        assert density(hs[k - 1], k, st.p, pl.o)[0] == pytest.approx(rs[k - 1], rel=1e-12)
        hm = math.sqrt(hs[k] * hs[k - 1])  # log-midpoint: the geometric mean of the densities
        assert density(hm, k, st.p, pl.o)[0] == pytest.approx(math.sqrt(rs[k] * rs[k - 1]), rel=1e-12)
    assert density(8.0e5, len(hs), st.p, pl.o) == (0.0, 0.0)
    assert len(DEFAULT_ALTITUDES) == len(hs)
    k = pl.c.kernels
    y = st.y.copy()
    a = np.array(k.acceleration(0.0, y, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))
    vr = y[3:6] - np.cross([0, 0, 7.2921e-5], y[:3])
    rho = density(np.linalg.norm(y[:3]) - 6378160.0, st.d[pl.od], st.p, pl.o)[0]
    assert np.linalg.norm(a) == pytest.approx(0.5 * rho * (vr @ vr) * 0.03, rel=1e-12)
    J = np.zeros((3, 10))
    k.jacobian(0.0, y, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od, J)
    for j in range(6):
        h = 1.0 if j < 3 else 1e-3
        yp, ym = y.copy(), y.copy()
        yp[j] += h
        ym[j] -= h
        col = (np.array(k.acceleration(0.0, yp, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))
               - np.array(k.acceleration(0.0, ym, (0.0, 0.0, 0.0), st.p, pl.o, st.d, pl.od))) / (2 * h)
        assert J[:, j] == pytest.approx(col, rel=1e-6, abs=1e-9 * np.abs(a).max())


def test_umbra_function_is_the_distance_to_the_cone():
    """The shadow function against the umbra's geometry (MAESTRO's SHADOW, l. 7594): zero on
    the cone tangent to the Moon, half-angle sin(alpha) = (R_sun - R)/d, at points built
    from that geometry (1e-6 m), negative inside it, positive outside; the apex at R/sin(alpha)
    behind the Moon."""
    from wb_builtin.forces.solar_pressure import SUN_RADIUS, _sun, shadow

    st = _stage("    - use: solar-pressure\n")
    pl = _term(st, "forces.solar-pressure")
    R = 1.7374e6  # the Moon's radius (Table I radii of workbench.constants)
    s = np.array(_sun(0.0, st.p, pl.o))
    ds = np.linalg.norm(s)
    u = -s / ds
    sa = (SUN_RADIUS - R) / ds
    ca = math.sqrt(1 - sa * sa)
    side = np.cross(u, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    y = st.y.copy()
    for x in (0.1 * R, 10 * R, 100 * R):
        rho = (R - x * sa) / ca  # the cone's surface
        for off, sign in ((0.0, 0), (-1e3, -1), (1e3, 1)):
            y[:3] = x * u + (rho + off) * side
            g = shadow(0.0, y, st.p, pl.o, 0)
            if sign == 0:
                assert abs(g) < 1e-6, (x, g)
            else:
                assert np.sign(g) == sign
    y[:3] = 1.01 * (R / sa) * u  # beyond the apex: lit
    assert shadow(0.0, y, st.p, pl.o, 0) > 0
