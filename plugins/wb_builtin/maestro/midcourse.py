"""MAESTRO mode 3, midcourse guidance (PROTO and MDCORS, CR-132910 l. 416-437, 4682-4862,
6687-6770; SENSO l. 7440-7442; inventory 2.3): the velocity correction DV at the execution
time that brings the case's coast to its target's B-plane constraints.

The case's own trajectory (its force model: the central body, the target from the case's
ephemeris, ...) is flown to the execution time ``execution_time`` (s from the case's start);
Psi(DV) flies it from there with the impulse DV added to closest approach of ``target``
(the case needs ``{use: approach, body: TARGET, stop: closest}``) and computes the B-plane
there (:func:`workbench.bplane.bplane`, T = S x z of the case's frame). The constraint errors
Psi-bar - Psi are nulled by :func:`workbench.guidance.target` (secant partials with
perturbation ``dink``, steps limited to ALIMIT = ``mclim`` ``dink``, at most ``nt`` trials,
partials regenerated on the first ``ngropt``) for the law ``law``:

* ``minimum-fuel`` (MFG): B.T and B.R;
* ``fixed-time-of-arrival`` (FTA): B.T, B.R and the time of closest approach
  ``flight_time`` (s from the case's start);
* ``fixed-target-energy`` (FTE): B.T, B.R and the approach's v-infinity ``v_infinity``;
* ``variable-target-energy`` (VTE): B.T, B.R and the circular excess v_p - sqrt(mu / r_p)
  at closest approach, the retro speed ``excess`` (a retro of that Delta-v at periapsis
  leaves the circle of radius r_p: the target energy follows the periapsis);
* ``minimum-total-fuel`` (MTF): FTA inside MINTF's search of the flight time for the least
  total correction fuel (:func:`minimum_total_fuel`).

``constraints: b-plane`` targets (``b_t``, ``b_r``) (IBTR 1); ``constraints: periapsis``
(IBTR 2) the periapsis radius ``radius`` and inclination ``inclination``: as in MDCORS the
correction is still solved from B.T and B.R errors, the desired B-vector being computed at
every evaluation from r_p, i and the actual asymptote (l. 4785; :func:`workbench.pretarget.arrival`,
``above`` picks the miss vector above or below the equator). ``jet: true`` starts from
JET's patched-conic correction (:func:`workbench.pretarget.jet`, to r_p and i at the flight
time, the stretch 1.015 of l. 4155) instead of DV = 0.

The block: the execution state, the first guess, each trial (DV, Psi), the correction
(vector, size, critical direction of the last partials and the correction's part along
it), the achieved and desired constraints, and POST's fuel and burn time (``isp``,
``flow_rate``: :func:`workbench.finite_burn.burn_time`) and fuel budget (:func:`post`: the
retro of ``retro_fuel`` at closest approach, the trim to ``radius`` and ``inclination``). ``scan_count`` > 1 scans the
execution times ``execution_time`` + k ``scan_step`` (PROTO with KTF = 0), each solved from
zero, listed under ``scan``; the block's own correction is the first time's.

Also in POST (:mod:`wb_builtin.maestro.post`): the retro's time and spin axis, the spin-axis-Sun
angles at the midcourse and the retro with SUNMIN's least angles while turning (from the
attitude ``right_ascension``, ``declination`` before the midcourse) and the attitude fuel
(``attitude_fuel`` per radian), the shadows of the post-retro orbit, and BELL's
execution-error statistics at ``probability`` % (``sigma_pointing``, ``sigma_magnitude``;
with ``second_time`` the expected second correction). ``flight_time_count`` > 0 adds PROTO's
flight-time scan (KTF > 0) and ``fixed_attitude_count`` > 0 replaces the targeting by FIXATG's
fixed-attitude scan (KTF < 0; :mod:`wb_builtin.maestro.scans`). ``verify`` (mode 5) flies the
burn both by MCBURN's closed form and on the engine (:mod:`wb_builtin.maestro.verification`).

Inclinations, the B-plane's T = S x k and the desired B-vector take k as ``equator`` says:
``frame`` (the default and the behaviour before the option) z of the case's frame; ``body``
the target's true equator of date (MAESTRO's lunar true equator, M50LEQ, for the Moon),
taken at each closest approach. JET's first guess uses the pole at the flight time.

:func:`solve` is the solver as a function of a :class:`Coast` (the case's flights from any
execution state) and the spec, without file I/O, for reuse per Monte Carlo sample.
"""

from __future__ import annotations

import math
import time

import numpy as np

from workbench import finite_burn, guidance, pretarget
from workbench.bplane import bplane
from workbench.constants import BODIES, mu_of
from workbench.plugin import IM, IR, IV, Key, Section

from . import post as post_geometry
from . import scans
from .common import G0, fuel, result, vec

plugin_api = "1.0"

LAWS = ("minimum-fuel", "fixed-time-of-arrival", "fixed-target-energy", "variable-target-energy",
        "minimum-total-fuel")
THIRD = {"fixed-time-of-arrival": "flight_time", "fixed-target-energy": "v_infinity",
         "variable-target-energy": "excess", "minimum-fuel": "flight_time", "minimum-total-fuel": "flight_time"}


def _check(values, fail):
    if values["flight_time_count"] and values["fixed_attitude_count"]:
        fail("fixed_attitude_count", "give the flight-time scan (flight_time_count, KTF > 0) or the fixed-attitude "
                                     "scan (fixed_attitude_count, KTF < 0), not both")
    if values["law"] == "fixed-time-of-arrival" and values["flight_time"] is not None and \
            not values["flight_time"] > values["execution_time"]:
        fail("flight_time", f"expected a time of arrival after the execution time "
                            f"({values['execution_time']:g} s), got {values['flight_time']:g} s")
    if values["law"] == "fixed-target-energy" and values["v_infinity"] is None:
        fail("v_infinity", "the fixed-target-energy law needs the approach's v-infinity (e.g. 620 m/s)")
    if values["law"] == "variable-target-energy" and values["excess"] is None:
        fail("excess", "the variable-target-energy law needs the circular excess (the retro's Delta-v, "
                       "e.g. 650 m/s)")


SECTION = Section("midcourse", "Midcourse guidance (MAESTRO mode 3)", (
    Key("execution_time", unit="s", low=0.0, default=7200.0, quantity="midcourse.execution_time",
        doc="TMC: the execution time, from the case's start"),
    Key("law", type="choice", choices=LAWS, default="minimum-fuel", doc="KGLAW: the guidance law"),
    Key("constraints", type="choice", choices=("b-plane", "periapsis"), default="periapsis",
        doc="IBTR: 1 B.T and B.R; 2 the periapsis radius and inclination"),
    Key("target", type="choice", choices=tuple(BODIES), default="moon", doc="the body approached"),
    Key("b_t", unit="km", default=6.0e6, doc="BVD(1): desired B.T (constraints: b-plane)"),
    Key("b_r", unit="km", default=6.0e6, doc="BVD(2): desired B.R (constraints: b-plane)"),
    Key("radius", unit="km", low=0.0, strict_low=True, default=2.838e6, doc="PSID(1): desired periapsis radius"),
    Key("inclination", unit="deg", low=0.0, high=math.pi, default=math.radians(116.5),
        doc="PSID(2): desired inclination of the approach (about z of the case's frame, or the target's equator: "
            "equator)"),
    Key("above", type="flag", default=True, doc="the miss vector above the equator (sin theta >= 0) or below"),
    Key("flight_time", unit="s", low=0.0, strict_low=True, doc="PSID(3): time of closest approach from the "
        "case's start (FTA); default the uncorrected flight's"),
    Key("v_infinity", unit="m/s", low=0.0, strict_low=True, doc="PSID(4): desired v-infinity (FTE)"),
    Key("excess", unit="m/s", low=0.0, strict_low=True, doc="PSID(5): desired circular excess at periapsis (VTE)"),
    Key("tol_b_t", unit="km", low=0.0, strict_low=True, default=1.0e4, doc="TOL(1): B.T tolerance"),
    Key("tol_b_r", unit="km", low=0.0, strict_low=True, default=1.0e4, doc="TOL(2): B.R tolerance"),
    Key("tol_time", unit="s", low=0.0, strict_low=True, default=10.0, doc="TOL(3): time-of-arrival tolerance"),
    Key("tol_v_infinity", unit="m/s", low=0.0, strict_low=True, default=0.1, doc="TOL(4): v-infinity tolerance"),
    Key("tol_excess", unit="m/s", low=0.0, strict_low=True, default=0.1, doc="TOL(5): circular-excess tolerance"),
    Key("dink", unit="m/s", low=0.0, strict_low=True, default=guidance.DINK, doc="DINK: the secant perturbation"),
    Key("mclim", low=0.0, strict_low=True, default=100.0, doc="MCLIM: the step limit ALIMIT in DINKs"),
    Key("nt", type="whole", low=1, high=200, default=20, doc="NT: the most trials"),
    Key("ngropt", type="whole", low=1, high=200, default=20, doc="NGROPT: trials with new partials"),
    Key("jet", type="flag", default=False, doc="MCKLUG: start from JET's patched-conic correction"),
    Key("first_method", type="choice", choices=("case", "multiconic"), default="case",
        doc="KMETHP: the trajectories of the first targeting pass; multiconic targets on multiconic flights "
            "first, then restarts the case's precise targeting from that answer and its partials"),
    Key("multiconic_step", unit="s", low=0.0, strict_low=True, default=600.0,
        doc="the multiconic method's step (first_method: multiconic)"),
    Key("staged", type="flag", default=True, doc="a three-constraint law starts from the minimum-fuel solution (its "
        "partials reused), as MINTF starts from MFG's"),
    Key("soi", unit="km", low=0.0, strict_low=True, default=6.6e7, doc="JET's patch radius about the target"),
    Key("verify", type="flag", default=False, doc="mode 5: fly the solution with the burn of finite length "
        "centred on the execution time, by MCBURN's closed form and by the engine (thrust held inertially fixed)"),
    Key("retro_fuel", unit="kg", low=0.0, strict_low=True, default=71.1, doc="WRETRO: the retro fuel (POST, MTF)"),
    Key("isp_retro", unit="s", low=0.0, strict_low=True, default=282.5, doc="ASPR: the retro motor's Isp"),
    Key("drop", unit="kg", low=0.0, default=0.0, doc="WDROP: mass dropped after the retro"),
    Key("mintf_step", unit="s", low=0.0, strict_low=True, default=1800.0,
        doc="MINTF's step of the flight time (minimum-total-fuel)"),
    Key("scan_count", type="whole", low=1, high=100, default=1, doc="JMC: execution times scanned (KTF = 0)"),
    Key("scan_step", unit="s", low=0.0, strict_low=True, default=7200.0, doc="DELTMC: the step between them"),
    Key("flight_time_count", type="whole", low=0, high=100, default=0,
        doc="KTF > 0: flight times scanned by FTA at each execution time, from flight_time"),
    Key("flight_time_step", unit="s", low=0.0, strict_low=True, default=3600.0,
        doc="the step of the flight-time scan (MAESTRO: one hour)"),
    Key("fixed_attitude_count", type="whole", low=0, high=1000, default=0,
        doc="-KTF: the fixed-attitude scan (FIXATG), correction magnitudes 0 .. count dv_step along "
            "right_ascension, declination; no targeting"),
    Key("dv_step", unit="m/s", low=0.0, strict_low=True, default=guidance.DINK,
        doc="the magnitude step of the fixed-attitude scan (MAESTRO: DINK)"),
    Key("attitude_step", unit="deg", low=0.0, default=math.radians(1.0),
        doc="CONE: the step between the fixed-attitude scan's directions"),
    Key("attitude_ra_steps", type="whole", low=1, high=50, default=1,
        doc="JRA: right ascensions of the fixed-attitude scan, centred on right_ascension"),
    Key("attitude_dec_steps", type="whole", low=1, high=50, default=1,
        doc="JDEC: declinations of the fixed-attitude scan, centred on declination"),
    Key("right_ascension", unit="deg", default=0.0, doc="RAI: the spin axis before the midcourse (POST's turn "
        "and Sun angles) and the fixed-attitude scan's thrust direction, right ascension in the case's frame"),
    Key("declination", unit="deg", low=-0.5 * math.pi, high=0.5 * math.pi, default=0.0,
        doc="DECI: its declination"),
    Key("attitude_fuel", unit="kg", low=0.0, default=0.1678, doc="AFUEL: attitude fuel per radian of turn (kg/rad)"),
    Key("equator", type="choice", choices=post_geometry.EQUATORS, default="frame",
        doc="what inclinations and B-plane T = S x k are measured about: frame, z of the case's frame; body, the "
            "target's true equator of date (MAESTRO's lunar true equator for the Moon)"),
    Key("probability", unit="1", low=0.0, high=99.9999, default=95.0,
        doc="KPROB: BELL's probability level (%) of the execution-error statistics; 0 skips them"),
    Key("sigma_pointing", unit="deg", low=0.0, default=math.radians(0.7), doc="SIGATM: one-sigma pointing error"),
    Key("sigma_magnitude", unit="1", low=0.0, default=0.02,
        doc="SIGDVM: one-sigma proportional error of the correction's size (a fraction)"),
    Key("second_time", unit="s", low=0.0, strict_low=True,
        doc="TMC2: the time of a second correction (BELL's EXV2, EXFUEL), from the case's start"),
    Key("isp", unit="s", low=0.0, strict_low=True, default=226.0, doc="ASPMC: the midcourse motor's Isp"),
    Key("flow_rate", unit="kg/s", low=0.0, strict_low=True, default=0.02204,
        doc="the midcourse motor's flow rate (Table I motor 1 at ignition), for the burn time"),
), doc="MAESTRO mode 3: the midcourse correction at the execution time that meets the B-plane constraints at "
       "closest approach of the target, by the guidance law's secant iteration on the case's flights.",
    owner="wb-builtin", quantities=("midcourse.execution_time",), manual="CR-132910 l. 416-437, 4682-4862",
    template="{execution_time: 2 h, law: minimum-fuel}", check=_check)


class Coast:
    """The case's flight from the execution state with an impulse, to closest approach."""

    def __init__(self, case, registry, spec):
        from workbench.engine.flight import FlightModel

        if case.initial_form != "cartesian":
            raise ValueError(f"the midcourse mode starts from a Cartesian initial_state (this case's is "
                             f"{case.initial_form})")
        self.model = FlightModel(case, registry)
        self.case, self.registry = case, registry
        self._burn = None
        self.inputs = dict(case.inputs)
        self.spec = spec
        self.central = case.central_body
        self.target = spec["target"]
        self.mu_t = mu_of(self.target)
        self.epoch = float(self.inputs.get("epoch", 0.0))
        self.duration = float(self.inputs["stage[1].duration"])
        self.t_exec = float(self.inputs.get("midcourse.execution_time", spec["execution_time"]))
        self.flights = 0
        self.last = self.last_state = None
        frame = getattr(self.model.ephemeris, "frame", None)
        try:
            spec["pole_at"] = post_geometry.PoleAt(spec["equator"], self.target, frame, self.epoch)
        except ValueError as exc:
            raise ValueError(f"equator: {exc}") from None

    def fly(self, t_start: float, y, duration: float):
        inputs = dict(self.inputs)
        for k, ax in enumerate("xyz"):
            inputs[f"initial.{ax}"], inputs[f"initial.v{ax}"] = float(y[k]), float(y[3 + k])
        inputs["epoch"] = self.epoch + t_start
        inputs["stage[1].duration"] = duration
        inputs["stage[1].mass"] = float(y[6])
        self.flights += 1
        return self.model.fly(inputs)

    def execution_state(self):
        """The state (r, v, m) at the execution time, flown from the case's start."""
        return self.state_at(self.t_exec)

    def state_at(self, t: float, y=None, t_from: float = 0.0):
        """The state (r, v, m) at ``t`` (s from the case's start), flown from the case's start
        or from ``y`` at ``t_from``."""
        if y is None:
            start = self.model.initial_state(self.inputs)
            y = np.concatenate([start[IR:IR + 3], start[IV:IV + 3], [start[IM]]])
        if t == t_from:
            return np.array(y, float)
        f = self.fly(t_from, y, t - t_from)
        if not f.ok or len(f.event_times("closest-approach")) or abs(f.final_t - (t - t_from)) > 1e-6:
            raise ValueError(f"the flight to {t:g} s did not reach it: {f.message}")
        y = f.final_y
        return np.concatenate([y[IR:IR + 3], y[IV:IV + 3], [y[IM]]])

    def arrive(self, y_exec, dv, t_from: float | None = None):
        """The target-relative state and time (from the case's start) at closest approach
        after the impulse ``dv`` at ``t_from`` (default the execution time); None when the
        flight does not get there."""
        t_from = self.t_exec if t_from is None else t_from
        y = np.array(y_exec, float)
        y[3:6] += dv
        f = self.fly(t_from, y, self.duration - t_from)
        if not f.ok or not len(f.event_times("closest-approach")):
            return None
        t = t_from + f.final_t
        xb = self.model.body_state(self.target, self.central, self.epoch + t)
        return f.final_y[IR:IR + 3] - xb[:3], f.final_y[IV:IV + 3] - xb[3:], t

    def state_of_target(self, t_abs):
        return self.model.body_state(self.target, self.central, t_abs)

    def engine_burn(self):
        """Mode 5's model of the burn and the coast after it (compiled on first use)."""
        from .verification import EngineBurn

        if self._burn is None:
            self._burn = EngineBurn(self.case, self.registry, self.target)
        return self._burn


def pole(spec, t) -> np.ndarray:
    """The reference pole (``equator``) at ``t`` s from the case's start, in the case's frame."""
    at = spec.get("pole_at")
    return np.array([0.0, 0.0, 1.0]) if at is None or t is None else at(t)


def desired_b(spec, bp, mu_t: float, k=(0.0, 0.0, 1.0)):
    """(B.T, B.R) desired: given (IBTR 1), or from r_p, i about ``k`` and the actual asymptote (IBTR 2)."""
    if spec["constraints"] == "b-plane":
        return spec["b_t"], spec["b_r"]
    v_inf = math.sqrt(max(bp.c3, 0.0))
    far = 1e3 * spec["radius"]  # the asymptote as the state far away: V^2 = v_inf^2 + 2 mu / r
    V = math.sqrt(v_inf * v_inf + 2.0 * mu_t / far) * bp.s
    arr = pretarget.arrival(V, spec["radius"], spec["inclination"], far, mu_t, pole=k, above=spec["above"])
    return float(arr.B @ bp.t), float(arr.B @ bp.r)


def measures(spec, mu_t: float, rel, v_rel, t) -> dict:
    k = pole(spec, t)
    bp = bplane(mu_t, rel, v_rel, departure=False, pole=k)
    h = np.cross(rel, v_rel)
    r_p = float(np.linalg.norm(rel))
    v_p = float(np.linalg.norm(v_rel))
    bt_d, br_d = desired_b(spec, bp, mu_t, k)
    return {"b_t": bp.b_t, "b_r": bp.b_r, "desired_b_t": bt_d, "desired_b_r": br_d, "periapsis": bp.periapsis,
            "radius_at_closest_approach": r_p,
            "inclination": math.acos(max(-1.0, min(1.0, float(h @ k) / np.linalg.norm(h)))),
            "v_infinity": math.sqrt(bp.c3) if bp.c3 > 0 else math.nan, "flight_time": t,
            "excess": v_p - math.sqrt(mu_t / r_p)}


class MidcourseMode:
    """MAESTRO mode 3 on the case's coast."""

    description = ("midcourse guidance (MAESTRO mode 3): the correction at the execution time meeting the "
                   "B-plane constraints at closest approach, by MFG, FTA, FTE, VTE or MTF with secant partials")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "midcourse" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        t0 = time.perf_counter()
        spec = dict(case.sections["midcourse"])
        try:
            coast = Coast(case, registry, spec)
        except ValueError as exc:
            return result(case, "midcourse", "failed", f"midcourse: {exc}", t0, {})
        first_time = coast.t_exec
        if spec["fixed_attitude_count"]:
            return fixed_attitude(case, coast, spec, t0, should_stop)
        rows, block, statuses, tf_rows = [], None, [], []
        for k in range(int(spec["scan_count"])):
            if k and should_stop is not None and should_stop():
                break
            coast.t_exec = first_time + k * spec["scan_step"]
            try:
                one = solve(coast, dict(spec))
                one["post"]["statistics"] = post_geometry.execution_statistics(coast, spec, one, measures, post)
                if spec["flight_time_count"]:
                    tf_rows += scans.flight_time_scan(coast, spec, one, int(spec["flight_time_count"]),
                                                      spec["flight_time_step"], solve)
            except ValueError as exc:
                if block is None:
                    return result(case, "midcourse", "failed", f"midcourse: {exc}", t0, {}, trajectories=coast.flights)
                rows.append({"execution_time": coast.t_exec, "converged": False, "message": str(exc)})
                statuses.append(False)
                continue
            block = block or one
            statuses.append(one["converged"])
            rows.append({key: one[key] for key in ("execution_time", "converged", "message", "trials", "dv", "dv_size",
                                                   "fuel", "burn_time")})
            rows[-1]["post"] = {key: one["post"].get(key) for key in ("total_fuel", "trim_dv", "retro_ignition_time",
                                                                      "sun", "statistics")}
            rows[-1]["achieved"] = {key: one["achieved"][key] for key in ("b_t", "b_r", "radius_at_closest_approach",
                                                                         "inclination", "flight_time")}
        if spec["scan_count"] > 1:
            block["scan"] = rows
        if tf_rows:
            block["flight_time_scan"] = tf_rows
            statuses += [r["converged"] for r in tf_rows]
        block["flights"] = coast.flights
        got, size = block["achieved"], block["dv_size"]
        status = "converged" if all(statuses) else "not-converged"
        msg = (f"midcourse {spec['law']} at {first_time:g} s: |DV| {size:.4f} m/s, {block['message']}; closest approach "
               f"{got['radius_at_closest_approach'] / 1e3:.3f} km, inclination {math.degrees(got['inclination']):.4f} deg, "
               f"B.T {got['b_t'] / 1e3:.3f} km, B.R {got['b_r'] / 1e3:.3f} km")
        msg += "; " + post_summary(block["post"])
        if len(rows) > 1:
            msg += "; scan: " + ", ".join(f"{r['execution_time'] / 3600:g} h {r.get('dv_size', math.nan):.3f} m/s"
                                          + ("" if r["converged"] else " (not converged)") for r in rows)
        if tf_rows:
            msg += "; flight times (FTA): " + ", ".join(
                f"{r['execution_time'] / 3600:g} h/{r['flight_time'] / 3600:g} h {r['dv_size']:.3f} m/s"
                + ("" if r["converged"] else " (not converged)") for r in tf_rows)
        return result(case, "midcourse", status, msg, t0, block, trajectories=coast.flights)


def post_summary(p: dict) -> str:
    """POST's printed line: fuel budget, retro, Sun angles, shadow, BELL's dispersions."""
    out = [f"POST: total correction fuel {p['total_fuel']:.3f} kg" if p.get("captured", True)
           else f"POST: not captured by the retro ({p['retro_dv']:.2f} m/s of retro_fuel at periapsis leaves no ellipse)"]
    if p.get("retro_ignition_time") is not None:
        out.append(f"retro at {p['retro_ignition_time'] / 3600:.3f} h (RA {math.degrees(p['retro_right_ascension']):.2f}"
                   f", Dec {math.degrees(p['retro_declination']):.2f} deg)")
    sun = p.get("sun")
    if sun:
        out.append(f"spin axis to Sun {math.degrees(sun['midcourse']):.2f} deg at midcourse (least turning "
                   f"{math.degrees(sun['least_turning_to_midcourse']):.2f}), {math.degrees(sun['retro']):.2f} deg at "
                   f"retro (least turning {math.degrees(sun['least_turning_to_retro']):.2f})")
    sh = p.get("shadow")
    if sh:
        out.append(f"umbra {sh['umbra']['duration'] / 60:.2f} min, penumbra {sh['penumbra']['duration'] / 60:.2f} min "
                   f"per {sh['period'] / 3600:.3f} h orbit")
    st = p.get("statistics")
    if st:
        lv = st["at_level"]

        def fmt(k, label, scale, unit):
            return f"{label} {lv[k] / scale:.4g} {unit}" if lv.get(k) is not None else f"{label} -"
        out.append(f"{st['probability']:g} % execution errors: " + ", ".join(
            (fmt("radius_at_closest_approach", "r_p", 1e3, "km"), fmt("inclination", "i", math.pi / 180, "deg"),
             fmt("flight_time", "t_f", 1.0, "s"), fmt("total_fuel", "total fuel", 1.0, "kg"))))
        if st.get("second") and "expected_dv" in st["second"]:
            out.append(f"second correction at {st['second']['time'] / 3600:g} h: {st['second']['expected_dv']:.3f} m/s "
                       f"({st['second']['expected_fuel']:.3f} kg)")
    return ", ".join(out)


def fixed_attitude(case, coast: Coast, spec: dict, t0: float, should_stop=None):
    """The fixed-attitude scan (KTF < 0) at each execution time: no targeting, no POST."""
    rows = []
    first_time = coast.t_exec
    for k in range(int(spec["scan_count"])):
        if k and should_stop is not None and should_stop():
            break
        coast.t_exec = first_time + k * spec["scan_step"]
        try:
            rows += scans.fixed_attitude_scan(coast, spec, int(spec["fixed_attitude_count"]), spec["dv_step"],
                                              measures, post)
        except ValueError as exc:
            return result(case, "midcourse", "failed", f"midcourse: {exc}", t0, {"fixed_attitude_scan": rows},
                          trajectories=coast.flights)
    block = {"target": spec["target"], "right_ascension": spec["right_ascension"], "declination": spec["declination"],
             "fixed_attitude_scan": rows, "flights": coast.flights, "units": "SI: m, m/s, s, kg, rad"}
    reached = [r for r in rows if r["reached"]]
    msg = (f"midcourse fixed-attitude scan: {len(rows)} corrections along RA {math.degrees(spec['right_ascension']):.4f}"
           f" deg, Dec {math.degrees(spec['declination']):.4f} deg, {len(reached)} reach closest approach")
    if reached:
        msg += "; " + ", ".join(f"{r['dv_size']:.3f} m/s: {r['radius_at_closest_approach'] / 1e3:.1f} km "
                                f"{math.degrees(r['inclination']):.2f} deg" for r in reached[:: max(1, len(reached) // 6)])
    return result(case, "midcourse", "completed", msg, t0, block, trajectories=coast.flights)


def solve(coast: Coast, spec: dict, start=None, y_exec=None) -> dict:
    """The midcourse correction at ``coast.t_exec`` for the law of ``spec`` (its block);
    ``start`` (DV, partials) replaces the first guess and the staged MFG start; ``y_exec``
    (r, v, m at the execution time, SI) replaces the case's own state there (a Monte Carlo
    sample's: ``coast.state_at(coast.t_exec, y0)`` flies one from the case's start)."""
    law = spec["law"]
    if law == "minimum-total-fuel":
        return minimum_total_fuel(coast, spec, y_exec)
    own = y_exec is None  # mode 5 flies the burn from the case's own coast
    y_exec = coast.execution_state() if own else np.asarray(y_exec, float)
    first_pass = None
    if spec.get("first_method") == "multiconic" and start is None:
        from .multiconic_start import first_pass as multiconic_pass

        first_pass, start = multiconic_pass(coast, spec, solve, y_exec)
    nominal = coast.arrive(y_exec, np.zeros(3))
    if nominal is None:
        raise ValueError(f"the uncorrected flight does not reach closest approach of {spec['target']} within the "
                         "stage's duration")
    mu_t = coast.mu_t
    before = measures(spec, mu_t, *nominal)
    if spec["flight_time"] is None:
        spec["flight_time"] = before["flight_time"]
    third = THIRD[law]
    want3 = spec[third]

    def psi(dv):
        got = coast.arrive(y_exec, np.asarray(dv, float))
        if got is None:
            return np.full(3, math.nan)
        m = measures(spec, mu_t, *got)
        coast.last, coast.last_state = m, got
        return np.array([m["desired_b_t"] - m["b_t"], m["desired_b_r"] - m["b_r"], want3 - m[third]])

    tolerances = [spec["tol_b_t"], spec["tol_b_r"]]
    if law != "minimum-fuel":
        tolerances.append({"flight_time": spec["tol_time"], "v_infinity": spec["tol_v_infinity"],
                           "excess": spec["tol_excess"]}[third])
    guess, first = np.zeros(3), None
    if spec["jet"]:
        try:
            pre = pretarget.jet(coast.model.environment(coast.inputs).mu, y_exec[:3], y_exec[3:6],
                                coast.epoch + coast.t_exec, coast.epoch + spec["flight_time"], coast.state_of_target,
                                mu_t, spec["soi"], spec["radius"], spec["inclination"],
                                pole=pole(spec, spec["flight_time"]), above=spec["above"],
                                launch=coast.epoch, time_factor=1.015)
            guess = np.asarray(pre.dv, float)
            first = {"dv": vec(guess), "size": float(np.linalg.norm(guess)), "iterations": pre.iterations}
        except (ValueError, np.linalg.LinAlgError) as exc:
            first = {"failed": str(exc)}
    settings = dict(dink=spec["dink"], limit=spec["mclim"] * spec["dink"], trials=int(spec["nt"]),
                    regenerate=int(spec["ngropt"]))
    stage = None
    if start is not None:
        guess, settings["G0"] = np.asarray(start[0], float), start[1]
    elif law != "minimum-fuel" and spec["staged"]:
        pre_mfg = guidance.target(psi, guess, tolerances[:2], "minimum-fuel", **settings)
        stage = {"converged": pre_mfg.converged, "dv": vec(pre_mfg.dv), "trials": pre_mfg.trials,
                 "message": pre_mfg.message}
        if pre_mfg.converged:
            guess = pre_mfg.dv
            settings["G0"] = pre_mfg.G
    out = guidance.target(psi, guess, tolerances, law, **settings)
    final = psi(out.dv)  # the state of the answer (the last evaluation may be a perturbation)
    got = coast.last
    size = float(np.linalg.norm(out.dv))
    mass = float(y_exec[6])
    block = {
        "law": law, "constraints": spec["constraints"], "target": spec["target"],
        "execution_time": coast.t_exec, "execution_state": vec(y_exec[:6]), "mass": mass,
        "converged": out.converged, "message": out.message, "trials": out.trials,
        "jet": first, "first_pass": first_pass, "minimum_fuel_start": stage, "dv": vec(out.dv), "dv_size": size,
        "history": [{"trial": k, "dv": vec(d), "psi": vec(p)} for k, d, p in out.history],
        "tolerances": vec(tolerances), "psi": vec(final), "uncorrected": before, "achieved": got,
        "desired": {"radius": spec["radius"], "inclination": spec["inclination"], "b_t": got["desired_b_t"],
                    "b_r": got["desired_b_r"], third: want3},
        "fuel": fuel(mass, size, spec["isp"]),
        "burn_time": finite_burn.burn_time(size, mass, G0 * spec["isp"], spec["flow_rate"]),
        "post": post(spec, coast.mu_t, *coast.last_state[:2], mass, size, t=coast.last_state[2]),
        "units": "SI: m, m/s, s, kg, rad",
    }
    block["post"].update(post_geometry.midcourse_geometry(coast, spec, block))
    block["partials"] = None if out.G is None else [vec(row) for row in out.G]
    if out.G is not None:
        c3 = guidance.critical_direction(out.G)
        block["critical_direction"] = vec(c3)
        block["dv_along_critical"] = float(out.dv @ c3)
    if spec["verify"] and size > 0.0 and own:
        block["verification"] = verify(coast, spec, out.dv, block["burn_time"], got)
        from .verification import verify_engine

        eng = verify_engine(coast, spec, out.dv, block["burn_time"], got, measures)
        eng["minus_closed_form"] = {k: eng["achieved"][k] - block["verification"]["achieved"][k]
                                    for k in eng["shift"]}
        block["verification"]["engine"] = eng
    return block


def post(spec: dict, mu_t: float, rel, v_rel, mass: float, dv: float, t: float | None = None) -> dict:
    """POST's fuel budget (l. 6623-6645): the midcourse fuel, RETDV's retro Delta-v from the
    retro fuel (l. 7050-7082) fired at closest approach against the velocity, the post-retro
    orbit and TRIM's Hohmann trim to the circle of ``radius`` and ``inclination``; the total
    correction fuel is the midcourse fuel and the trim fuel. ``t`` (s from the case's start,
    the closest approach) dates the reference pole of ``equator: body``."""
    from workbench import retro, trim

    mc = fuel(mass, dv, spec["isp"])
    try:
        retro_dv, _, after = retro.retro_dv(dv, mass, spec["isp"], spec["isp_retro"], spec["retro_fuel"])
    except ValueError as exc:
        return {"midcourse_fuel": mc, "retro": str(exc), "total_fuel": math.inf}
    v = np.asarray(v_rel, float)
    o = retro.orbit_of(mu_t, rel, v * (1.0 - retro_dv / float(np.linalg.norm(v))), pole(spec, t))
    if o.captured:
        trim_dv = trim.hohmann(mu_t, o.p, o.e, o.inc, o.argp, spec["radius"], spec["inclination"]).total
    else:
        trim_dv = math.inf
    left = after - spec["drop"]
    trim_fuel = fuel(left, trim_dv, spec["isp"])
    return {"midcourse_fuel": mc, "retro_dv": retro_dv, "mass_after_retro": after, "captured": o.captured,
            "orbit": {"a": o.a, "e": o.e, "inclination": o.inc, "periapsis": o.r_p,
                      "apoapsis": o.r_a if math.isfinite(o.r_a) else None},
            "trim_dv": trim_dv if math.isfinite(trim_dv) else None,
            "trim_fuel": trim_fuel if math.isfinite(trim_fuel) else None, "total_fuel": mc + trim_fuel}


def minimum_total_fuel(coast: Coast, spec: dict, y_exec=None) -> dict:
    """MTF (MINTF, l. 4855-4859, 4868-4907): FTA solved inside a search of the flight time
    for the least total correction fuel (POST's midcourse and trim fuel), from the MFG
    solution's flight time in steps of ``mintf_step`` until the total rises, then the
    minimum of the parabola through the three points about the least, solved by FTA; the
    answer is the best point solved."""
    base = solve(coast, dict(spec, law="minimum-fuel"), y_exec=y_exec)
    points = [base]

    def total(block):
        return block["post"]["total_fuel"] if block["converged"] else math.inf

    def at(t_f, near):
        one = solve(coast, dict(spec, law="fixed-time-of-arrival", flight_time=t_f, staged=False),
                    start=(near["dv"], np.array(near["partials"]) if near["partials"] else None), y_exec=y_exec)
        points.append(one)
        return one

    t_f, step = base["achieved"]["flight_time"], spec["mintf_step"]
    up = at(t_f + step, base)
    if total(up) > total(base):
        step, prev = -step, base
    else:
        prev, t_f = up, t_f + step
    for _ in range(20):  # walk downhill until the total rises
        t_f += step
        nxt = at(t_f, prev)
        if total(nxt) >= total(prev):
            break
        prev = nxt
    solved = [p for p in points if math.isfinite(total(p))]
    if len(solved) >= 3:
        times = [p["achieved"]["flight_time"] for p in solved]
        k = int(np.argmin([total(p) for p in solved]))
        order = np.argsort(times)
        j = int(np.where(order == k)[0][0])
        if 0 < j < len(order) - 1:
            tri = [solved[order[i]] for i in (j - 1, j, j + 1)]
            a, b, _ = np.polyfit([p["achieved"]["flight_time"] for p in tri], [total(p) for p in tri], 2)
            if a > 0.0:
                at(-b / (2.0 * a), tri[1])
    best = min(points, key=total)
    out = dict(best, law="minimum-total-fuel")
    out["mintf"] = [{"law": p["law"], "flight_time": p["achieved"]["flight_time"], "dv_size": p["dv_size"],
                     "total_fuel": total(p), "converged": p["converged"]} for p in points]
    out["message"] = f"{best['message']} (the least total fuel of {len(points)} flight times, by {best['law']})"
    return out


def verify(coast: Coast, spec: dict, dv, t_b: float, impulsive: dict) -> dict:
    """Mode 5's check of a guidance solution with the burn of finite length: ignition half
    the burn before the execution time, the case's coast over the burn with MCBURN's
    closed-form increments (dV, dR and the first-order gravity correction, eqs. (13)-(23),
    :mod:`workbench.finite_burn`) added at burnout, then the flight to closest approach."""
    t_ig = coast.t_exec - 0.5 * t_b
    if t_ig < 0.0:
        raise ValueError(f"verification: the burn of {t_b:.6g} s centred on {coast.t_exec:g} s starts before the case")
    y_ig = coast.state_at(t_ig)
    y_bo = coast.state_at(t_ig + t_b, y_ig, t_ig)
    inc = finite_burn.increments(dv, t_b, float(y_ig[6]), G0 * spec["isp"], spec["flow_rate"])
    mu = coast.model.environment(coast.inputs).mu
    post = y_bo.copy()
    post[:3] += inc.dr
    post[6] = inc.mass_final
    got = coast.arrive(post, inc.dv + finite_burn.gravity_correction(mu, y_bo[:3], inc.dr_integral), t_ig + t_b)
    if got is None:
        raise ValueError("verification: the flight after the finite burn does not reach closest approach")
    m = measures(spec, coast.mu_t, *got)
    return {"ignition_time": t_ig, "burnout_time": t_ig + t_b, "burn_time": t_b, "ignition_state": vec(y_ig[:6]),
            "mass_at_burnout": inc.mass_final, "achieved": m,
            "shift": {k: m[k] - impulsive[k] for k in ("b_t", "b_r", "radius_at_closest_approach", "inclination",
                                                       "flight_time")},
            "model": "MCBURN closed form between the case's coasts"}
