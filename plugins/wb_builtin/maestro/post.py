"""POST's geometry and statistics for the MAESTRO modes (CR-132910 POST l. 6555-6645, BELL
l. 2193-2325, SUNMIN l. 8006-8047, SHORB2 l. 7703-7810; inventory 2.3, 5.1, 5.9):

* :func:`reference_pole`: the pole that inclinations (and B-plane T = S x k) are measured
  about: z of the case's frame (``equator: frame``, the default), or the true equator of the
  target (``equator: body``: MAESTRO's lunar true equator of date, M50LEQ, for the Moon;
  the IAU-like models of M50JPM for Mars and Jupiter; the Earth's true equator of date) at
  the time of the event, turned into the case's frame (ICRF, EME1950 or the J2000 ecliptic);
* :func:`sun_direction`: the spacecraft-to-Sun unit vector from the case's ephemeris;
* :func:`attitude_angles`: POST's spin-axis-Sun angles: at the midcourse (the spin axis
  along the correction), the least Sun angle while turning to it from the attitude before
  (SUNMIN) and the attitude fuel AFUEL x the turn; at the retro (TARGET's: at closest
  approach against the velocity, the spin axis along the velocity since the retro thrust is
  anti-parallel to it, l. 7113), its right ascension and declination, the Sun angle there
  and the least Sun angle turning from the midcourse attitude to it;
* :func:`station_views`: the tracking stations' view of a state (elevation, azimuth, range,
  range rate, VISIB's bin, occultation by the Moon; :func:`workbench.tracking.views`, Table
  I's eight stations) at the midcourse, at the retro (POST's KEL, KELR) and at mode 5's
  ignition (MCVERF l. 4676);
* :func:`shadow_summary`: the umbra and penumbra of the target on the post-retro orbit
  (SHORB2's crossings by :func:`workbench.shadow.orbit_shadow`, the Sun fixed at its
  direction at the retro), with the time spent in each per revolution;
* :func:`execution_statistics`: BELL: the execution errors of the correction (magnitude
  sigma_v^2 = sigma_res^2 + (sigma_prop |DV|)^2, pointing sigma_a on E and N) carried
  linearly to t_f, v-infinity, v_c (the circular excess), the total correction fuel, r_p,
  i, B.T and B.R by secant partials (perturbation DINK), at the probability level (PRX);
  with a second correction time, the expected second correction EXV2 = PRX sqrt(tr(M C
  M^T)), M = -(dB/dDV2)^-1 dB/dDV1 over the law's constraints (MFG: the least-norm inverse,
  which is MAESTRO's adjoined row with the third column zeroed), and its fuel EXFUEL.

SI: m, m/s, s, kg, rad.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.sun_angles import angle, sun_min

from .common import G0, fuel, vec

EQUATORS = ("frame", "body")
#: the quantities BELL disperses (its SIGOUT, with B.T and B.R)
BELL_QUANTITIES = ("flight_time", "v_infinity", "excess", "total_fuel", "radius_at_closest_approach",
                   "inclination", "b_t", "b_r")
#: the constraints the second correction nulls, by guidance law (l. 2300-2310)
SECOND_CONSTRAINTS = {"minimum-fuel": ("b_t", "b_r"), "fixed-time-of-arrival": ("b_t", "b_r", "flight_time"),
                      "minimum-total-fuel": ("b_t", "b_r", "flight_time"),
                      "fixed-target-energy": ("b_t", "b_r", "v_infinity"),
                      "variable-target-energy": ("b_t", "b_r", "excess")}
_Z = (0.0, 0.0, 1.0)


def frame_to_eme1950(frame: str) -> np.ndarray:
    """The rotation from the case's frame (``icrf``, ``eme1950``, ``ecliptic``: J2000's) to EME1950."""
    from workbench import frames

    if frame == "eme1950":
        return np.eye(3)
    if frame == "icrf":
        return frames.ICRF_TO_EME1950
    if frame == "ecliptic":
        return frames.ICRF_TO_EME1950 @ np.array(frames._k.rot1(-84381.448 * frames.ARCSEC))
    raise ValueError(f"equator: body needs a fixed frame (icrf, eme1950, ecliptic), the case's is {frame!r}")


def reference_pole(equator: str, body: str, frame: str | None, t_abs: float) -> np.ndarray:
    """The unit pole about which inclinations are measured, in the case's frame, at TDB
    seconds ``t_abs`` past J2000."""
    if equator == "frame":
        return np.array(_Z)
    from workbench import frames

    m = frames.body_fixed(body, frames.mjd_from_tdb_seconds(t_abs))  # EME1950 -> the body's equator
    return frame_to_eme1950(frame or "icrf").T @ np.asarray(m[2], dtype=float)


class PoleAt:
    """t -> the reference pole at ``t`` s after ``epoch`` (TDB s past J2000): a plain object
    (not a closure) so that a spec holding it pickles to a Monte Carlo worker."""

    def __init__(self, equator: str, body: str, frame: str | None, epoch: float = 0.0):
        self.equator, self.body, self.frame, self.epoch = equator, body, frame, float(epoch)
        if equator != "frame":
            reference_pole(equator, body, frame, 0.0)  # fail early for a body or frame without a model

    def __call__(self, t: float) -> np.ndarray:
        return reference_pole(self.equator, self.body, self.frame, self.epoch + t)



def sun_direction(model, central: str, t_abs: float, r) -> np.ndarray | None:
    """The unit vector from the spacecraft at ``r`` (about ``central``) to the Sun; None
    without an ephemeris."""
    r = np.asarray(r, dtype=float)
    if central == "sun":
        return -r / np.linalg.norm(r)
    if getattr(model, "ephemeris", None) is None:
        return None
    d = np.asarray(model.body_state("sun", central, t_abs)[:3], dtype=float) - r
    return d / np.linalg.norm(d)


def _ra_dec(u) -> tuple[float, float]:
    u = np.asarray(u, dtype=float) / np.linalg.norm(u)
    return math.atan2(u[1], u[0]), math.asin(max(-1.0, min(1.0, u[2])))


def attitude_angles(sun_mc, sun_retro, before, dv, v_periapsis, attitude_fuel: float) -> dict:
    """POST's items 2, 4, 5, 10, 11, 13, 15: ``before`` the spin axis before the midcourse,
    ``dv`` the correction, ``v_periapsis`` the velocity at closest approach (target-relative),
    the Sun directions at the midcourse and at the retro (None: no ephemeris)."""
    before = np.asarray(before, dtype=float)
    mc = np.asarray(dv, dtype=float) if np.linalg.norm(dv) > 0.0 else before  # no burn: no turn
    axis_retro = np.asarray(v_periapsis, dtype=float) / np.linalg.norm(v_periapsis)
    ra, dec = _ra_dec(axis_retro)
    turn = angle(before, mc)
    out = {"turn_to_midcourse": turn, "attitude_fuel": attitude_fuel * turn,
           "retro_spin_axis": vec(axis_retro), "retro_right_ascension": ra, "retro_declination": dec,
           "turn_to_retro": angle(mc, axis_retro)}
    if sun_mc is None or sun_retro is None:
        out["sun"] = None
        return out
    out["sun"] = {"midcourse": angle(mc, sun_mc), "least_turning_to_midcourse": sun_min(before, mc, sun_mc),
                  "retro": angle(axis_retro, sun_retro), "least_turning_to_retro": sun_min(mc, axis_retro, sun_retro)}
    return out


def station_views(coast, t: float, r, v) -> list[dict] | None:
    """The manual's stations' view (:func:`workbench.tracking.views`) of the state ``r``, ``v``
    (m, m/s, about ``coast.central`` in the case's frame) at ``t`` s after the case's epoch;
    None without an ephemeris in a frame the tracking geometry takes (ICRF, the J2000
    ecliptic)."""
    from workbench import tracking

    eph = getattr(coast.model, "ephemeris", None)
    if eph is None or getattr(eph, "frame", None) not in tracking.FRAMES:
        return None
    return tracking.views(coast.epoch + t, r, v, eph, center=coast.central)


def shadow_summary(mu: float, r, v, sun_from_body, radius: float) -> dict | None:
    """The target's umbra and penumbra on the conic of (``r``, ``v``) about it (SHORB2) with
    the Sun at ``sun_from_body`` (m, from the body's centre); for an ellipse, the time in each
    per revolution. None for an orbit that is not elliptic."""
    from workbench import shadow
    from workbench.astro import mean_from_true

    r = np.asarray(r, dtype=float)
    v = np.asarray(v, dtype=float)
    h = np.cross(r, v)
    ev = np.cross(v, h) / mu - r / np.linalg.norm(r)
    e = float(np.linalg.norm(ev))
    p = float(h @ h) / mu
    if e >= 1.0:
        return None
    P = ev / e if e > 1e-10 else r / np.linalg.norm(r)
    Q = np.cross(h / np.linalg.norm(h), P)
    a = p / (1.0 - e * e)
    period = 2.0 * math.pi * math.sqrt(a**3 / mu)
    crossings = shadow.orbit_shadow(p, e, P, Q, sun_from_body, radius)
    out = {"period": period, "crossings": [{"true_anomaly": c.true_anomaly, "kind": c.kind, "entry": c.entry}
                                           for c in crossings],
           "region_at_retro": shadow.region(r, sun_from_body, radius)}
    for kind in (shadow.UMBRA, shadow.PENUMBRA):
        mine = [c for c in crossings if c.kind == kind]
        entry = next((c for c in mine if c.entry), None)
        exit_ = next((c for c in mine if not c.entry), None)
        if entry is None or exit_ is None:
            inside = shadow.region(r, sun_from_body, radius)
            always = bool(not mine and (inside == kind or (kind == shadow.PENUMBRA and inside == shadow.UMBRA)))
            out[kind] = {"duration": period if always else 0.0, "entry": None, "exit": None}
            continue
        dm = (mean_from_true(e, exit_.true_anomaly) - mean_from_true(e, entry.true_anomaly)) % (2.0 * math.pi)
        out[kind] = {"duration": dm / (2.0 * math.pi) * period, "entry": entry.true_anomaly,
                     "exit": exit_.true_anomaly}
    out["umbra_fraction"] = out[shadow.UMBRA]["duration"] / period
    return out


def execution_statistics(coast, spec: dict, block: dict, measures, post) -> dict | None:
    """BELL for the correction of ``block`` (the mode's solution at ``coast.t_exec``)."""
    from workbench import dispersions

    level = spec["probability"]
    if not level or level <= 0.0 or block["dv_size"] == 0.0:
        return None
    y = np.concatenate([block["execution_state"], [block["mass"]]])
    dv = np.asarray(block["dv"], dtype=float)
    mass = float(block["mass"])

    def quantities(d, y0=y, t_from=None, names=BELL_QUANTITIES):
        got = coast.arrive(y0, d, t_from)
        if got is None:
            return np.full(len(names), math.nan)
        m = measures(spec, coast.mu_t, *got)
        m["total_fuel"] = post(spec, coast.mu_t, got[0], got[1], mass, float(np.linalg.norm(d)), t=got[2])["total_fuel"]
        return np.array([m[k] for k in names], dtype=float)

    def secant(fun, d0):
        base = fun(d0)
        with np.errstate(invalid="ignore"):  # an uncaptured orbit's infinite fuel: no partial (None below)
            return np.column_stack([(fun(d0 + spec["dink"] * np.eye(3)[k]) - base) / spec["dink"] for k in range(3)])

    J = secant(quantities, dv)
    b = dispersions.bell(np.nan_to_num(J, nan=0.0, posinf=0.0, neginf=0.0), dv, spec["sigma_magnitude"],
                         spec["sigma_pointing"], level)
    finite = np.all(np.isfinite(J), axis=1)
    out = {"probability": level, "prx": dispersions.prx(level), "sigma_magnitude": spec["sigma_magnitude"],
           "sigma_pointing": spec["sigma_pointing"], "quantities": list(BELL_QUANTITIES),
           "sigma": {k: (float(s) if ok else None) for k, s, ok in zip(BELL_QUANTITIES, b.sigma, finite)},
           "at_level": {k: (float(s) if ok else None) for k, s, ok in zip(BELL_QUANTITIES, b.at_level, finite)},
           "partials": [vec(row) for row in J], "burn_covariance": [vec(row) for row in b.burn_covariance]}
    t2 = spec.get("second_time")
    if t2 is None:
        return out
    if not coast.t_exec < t2 < block["achieved"]["flight_time"]:
        out["second"] = {"time": t2, "message": "the second correction time is not between the first and the arrival"}
        return out
    names = SECOND_CONSTRAINTS[block["law"]]
    y1 = y.copy()
    y1[3:6] += dv
    y2 = coast.state_at(t2, y1, coast.t_exec)
    G2 = secant(lambda d: quantities(d, y2, t2, names), np.zeros(3))
    G1 = J[[BELL_QUANTITIES.index(k) for k in names]]
    M = -(np.linalg.pinv(G2) if len(names) == 2 else np.linalg.inv(G2)) @ G1
    E = M @ b.burn_covariance @ M.T
    exv2 = out["prx"] * math.sqrt(max(float(np.trace(E)), 0.0))
    left = mass * math.exp(-float(np.linalg.norm(dv)) / (G0 * spec["isp"]))
    out["second"] = {"time": t2, "constraints": list(names), "expected_dv": exv2,
                     "expected_fuel": fuel(left, exv2, spec["isp"]), "covariance": [vec(row) for row in E]}
    return out


def midcourse_geometry(coast, spec: dict, block: dict) -> dict:
    """POST's attitude, Sun and shadow items for the solution ``block`` at ``coast.t_exec``:
    the retro is TARGET's (NORMIN <= 0), at closest approach against the velocity."""
    from workbench.constants import BODIES

    from .scans import thrust_direction

    rel, v_rel, t_ca = coast.last_state
    y_exec = np.asarray(block["execution_state"], dtype=float)
    epoch = coast.epoch
    model = coast.model
    sun_mc = sun_direction(model, coast.central, epoch + coast.t_exec, y_exec[:3])
    xb = coast.state_of_target(epoch + t_ca)
    sun_retro = sun_direction(model, coast.central, epoch + t_ca, xb[:3] + rel)
    before = thrust_direction(spec["right_ascension"], spec["declination"])
    out = {"retro_ignition_time": t_ca,
           **attitude_angles(sun_mc, sun_retro, before, block["dv"], v_rel, spec["attitude_fuel"]),
           "stations_at_midcourse": station_views(coast, coast.t_exec, y_exec[:3],
                                                  y_exec[3:6] + np.asarray(block["dv"], dtype=float)),
           "stations_at_retro": station_views(coast, t_ca, xb[:3] + rel, xb[3:] + np.asarray(v_rel, dtype=float))}
    budget = block["post"]
    out["shadow"] = None
    if sun_retro is not None and budget.get("captured"):
        v = np.asarray(v_rel, dtype=float)
        after = v * (1.0 - budget["retro_dv"] / float(np.linalg.norm(v)))
        sun_from_target = (np.asarray(model.body_state("sun", coast.central, epoch + t_ca)[:3], dtype=float)
                           - xb[:3])
        out["shadow"] = shadow_summary(coast.mu_t, rel, after, sun_from_target, BODIES[coast.target][2])
    return out
