"""MAESTRO mode 4, the Monte Carlo simulation of the mission (MONTE, CR-132910 l. 4987-5120;
BELL l. 2193-2325; inventory 2.4, 5.9): the case's translunar coast with sampled injection
errors and sampled execution errors of its burns, each sample flown through the events
that ``kmonte`` (KMONTE) names with the midcourse mode's own functions (:class:`Coast`,
:func:`~wb_builtin.maestro.midcourse.solve`), then the statistics of every fuel and Delta-v
item, the probability of staying within the available fuel and histograms.

The case has the ``midcourse`` section (the guidance law, its constraints and target, the
motors and the retro: POST's inputs) and this ``montecarlo`` section, and says
``mode: montecarlo``. The events of a sample (KMONTE, l. 5061-5067):

* ``kmonte: 1``: no midcourse; the errant coast to closest approach, the retro and the trim;
* ``kmonte: 2`` / ``3``: one / two midcourses at ``midcourse.execution_time`` (TMC1) and
  ``second_time`` (TMC2), each re-targeted on the sample's own trajectory (pre-flight
  dispersion studies): the first from the anchor's correction with the anchor's partials,
  the second from zero with the partials at TMC2 about the once-corrected anchor, neither
  regenerating partials (NGROPT = 0, MCKLUG = 0, l. 5071);
* ``kmonte: -2`` / ``-3``: the first midcourse computed once on the anchor (the case's own
  state) and flown as is by every sample (in-flight use); a second one re-targeted.

A minimum-total-fuel law searches the flight time once, on the anchor; the samples are
re-targeted to that flight time by FTA. The JSON block holds the statistics and every
sample (written when the study ends, or stops); the CSV streams while it runs.

Each burn is executed with MONTE's errors (:func:`workbench.dispersions.executed_burn`): the
midcourses with ``sigma_magnitude`` (SIGDVM), ``sigma_pointing`` (SIGATM) and the 0.1 m/s
resolution, the retro (RETDV's Delta-v against the velocity at closest approach, as POST
fires it) with ``sigma_magnitude_retro`` and ``sigma_pointing_retro`` (SIGDVR, SIGATR) and
no resolution error. After the retro, TRIM's Hohmann transfer to the circle of
``midcourse.radius`` and ``midcourse.inclination`` (POST's trim). The correction fuel is
the midcourse fuel and the trim fuel; a sample stays within the fuel when it is captured,
its correction fuel is at most ``fuel_available`` (FTOT) and its attitude fuel at most
``attitude_fuel`` (ATFULA). The attitude fuel is ``attitude_rate`` (AFUEL, kg/rad) times the
angles the spin axis turns from burn to burn (midcourses, retro) **[inferred: the manual
names the inputs, not the success test, inventory 2.4]**.

The injection covariance is the 21 upper-triangle terms ``covariance`` (COV, SI: m^2, m^2/s,
m^2/s^2, row by row) or the standard deviations ``sigma_position`` and
``sigma_velocity`` (a diagonal covariance), in the inertial frame of the case's state or
the local tangent plane (``frame``, KCOV; COVERT). With a second time, BELL's linear
propagation of the first midcourse's execution errors gives the expected second
correction (:func:`workbench.dispersions.second_midcourse`) beside the samples'.

The samples run through :func:`workbench.montecarlo.run_samples` (``workers``, ``executor``:
a local pool or a Dask scheduler's address; ``workbench run --scheduler``). The CSV of
samples is streamed to ``samples_file`` (relative to the case's folder) as they come back.
"""

from __future__ import annotations

import math
import os
import threading
import time
import uuid
from dataclasses import dataclass

import numpy as np

from workbench.plugin import Key, Section

from .common import fuel, vec
from .midcourse import THIRD, Coast, measures, solve

plugin_api = "1.0"

_DEG = math.pi / 180.0

# the columns of the table of samples (SI), in order
COLUMNS = ("index", "status", "message", "dx", "dy", "dz", "dvx", "dvy", "dvz",
           "dv1", "dv1_executed", "fuel1", "trials1", "converged1",
           "dv2", "dv2_executed", "fuel2", "trials2", "converged2",
           "midcourse_dv", "midcourse_fuel", "closest_approach", "inclination", "flight_time",
           "retro_dv", "retro_dv_executed", "captured", "orbit_e", "orbit_periapsis", "orbit_apoapsis",
           "trim_dv", "trim_fuel", "correction_fuel", "attitude_angle", "attitude_fuel",
           "within_fuel", "within_attitude_fuel", "success",
           "d_dv1_x", "d_dv1_y", "d_dv1_z", "dv2_x", "dv2_y", "dv2_z", "flights")
# the fuel and Delta-v items of the statistics: column, title, display scale, unit
ITEMS = (("dv1", "first midcourse Delta-v", 1.0, "m/s"), ("dv2", "second midcourse Delta-v", 1.0, "m/s"),
         ("midcourse_dv", "midcourse Delta-v", 1.0, "m/s"), ("midcourse_fuel", "midcourse fuel", 1.0, "kg"),
         ("retro_dv_executed", "retro Delta-v executed", 1.0, "m/s"), ("trim_dv", "trim Delta-v", 1.0, "m/s"),
         ("trim_fuel", "trim fuel", 1.0, "kg"), ("correction_fuel", "correction fuel", 1.0, "kg"),
         ("attitude_fuel", "attitude fuel", 1.0, "kg"), ("closest_approach", "closest approach radius", 1e3, "km"),
         ("inclination", "inclination", _DEG, "deg"), ("orbit_e", "post-retro eccentricity", 1.0, ""))
PRINTED = ("midcourse_dv", "correction_fuel")  # the histograms printed
PLOTTED = ("midcourse_dv", "dv2", "trim_dv", "correction_fuel", "attitude_fuel", "closest_approach")  # --plots
MISSING_IS_INFINITE = ("trim_dv", "trim_fuel", "correction_fuel")  # None: not captured


def _check(values, fail):
    k = values["kmonte"]
    if k not in (1, 2, -2, 3, -3):
        fail("kmonte", f"expected 1 (retro and trim), 2 or -2 (one midcourse), 3 or -3 (two midcourses), got {k}")
    if abs(k) == 3 and values["second_time"] is None:
        fail("kmonte", "two midcourses (kmonte 3 or -3) need second_time (TMC2)")
    cov, sp, sv = values["covariance"], values["sigma_position"], values["sigma_velocity"]
    if cov is not None and (sp is not None or sv is not None):
        fail("covariance", "give the covariance or sigma_position and sigma_velocity, not both")
    if cov is not None:
        if not isinstance(cov, list) or len(cov) != 21 or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in cov):
            fail("covariance", f"expected the 21 upper-triangle terms (SI numbers, row by row), got {cov!r}")
        from workbench.dispersions import covariance_from_terms

        d = np.linalg.eigvalsh(covariance_from_terms(cov))
        if d.min() < -1e-12 * max(d.max(), 0.0):
            fail("covariance", f"the covariance is not positive semi-definite (eigenvalue {d.min():.6g})")
    elif (sp is None) != (sv is None):
        fail("sigma_position" if sp is not None else "sigma_velocity",  # the line of the one given
             "give both sigma_position and sigma_velocity (or the covariance)")
    for name in ("sigma_position", "sigma_velocity"):
        if values[name] is not None and min(values[name]) < 0.0:
            fail(name, f"expected standard deviations >= 0, got {values[name]}")
    pct = values["percentiles"]
    if not isinstance(pct, list) or not pct or not all(
            isinstance(p, (int, float)) and not isinstance(p, bool) and 0.0 <= p <= 100.0 for p in pct):
        fail("percentiles", f"expected a list of percentiles in [0, 100], got {pct!r}")
    ex = values["executor"]
    from workbench.executors import is_address

    if ex != "processes" and not is_address(ex):
        fail("executor", f"expected processes (the local pool) or a Dask scheduler address (tcp://host:port), "
                         f"got {ex!r}")


SECTION = Section("montecarlo", "Monte Carlo simulation (MAESTRO mode 4)", (
    Key("kmonte", type="whole", low=-3, high=3, default=2,
        doc="KMONTE: 1 retro and trim; 2 one midcourse; 3 two midcourses; negative: the first midcourse "
            "computed once on the anchor, positive: re-targeted per sample"),
    Key("samples", type="whole", low=1, high=10_000_000, default=50, doc="KMAX: the number of samples"),
    Key("seed", type="whole", low=0, default=17, doc="KSTART: the seed of numpy's PCG64 generator"),
    Key("frame", type="choice", choices=("inertial", "local-tangent-plane"), default="inertial",
        doc="KCOV: the covariance's frame, the case's inertial axes or R, (R x V) x R, R x V (COVERT)"),
    Key("covariance", type="table", doc="COV: the 21 upper-triangle terms of the injection covariance, row by row "
        "(SI: m^2, m^2/s, m^2/s^2)"),
    Key("sigma_position", type="vector", unit="m", doc="standard deviations of the position (a diagonal covariance)"),
    Key("sigma_velocity", type="vector", unit="m/s", doc="standard deviations of the velocity"),
    Key("second_time", unit="s", low=0.0, strict_low=True, doc="TMC2: the second midcourse's time, from the case's "
        "start (kmonte 3; BELL's second correction)"),
    Key("sigma_magnitude", low=0.0, default=0.01, doc="SIGDVM: the midcourse's proportional magnitude error "
        "(fraction)"),
    Key("sigma_pointing", unit="deg", low=0.0, default=1.0 * _DEG, doc="SIGATM: the midcourse's pointing error"),
    Key("sigma_magnitude_retro", low=0.0, default=0.005, doc="SIGDVR: the retro's proportional magnitude error"),
    Key("sigma_pointing_retro", unit="deg", low=0.0, default=1.0 * _DEG, doc="SIGATR: the retro's pointing error"),
    Key("resolution", unit="m/s", low=0.0, default=0.1, doc="the midcourse's resolution (uniform; 0.0001 km/s)"),
    Key("fuel_available", unit="kg", low=0.0, default=20.4, doc="FTOT: the correction fuel available"),
    Key("attitude_fuel", unit="kg", low=0.0, default=6.0, doc="ATFULA: the attitude fuel available"),
    Key("attitude_rate", unit="kg", low=0.0, default=0.1678, doc="AFUEL: attitude fuel per radian turned (kg/rad)"),
    Key("level", low=0.0, high=99.9999, strict_low=True, default=95.0, doc="PRX's probability level (%) of BELL's "
        "printed values and the probability's interval"),
    Key("percentiles", type="list", default=[5.0, 50.0, 95.0, 99.0], doc="the percentiles of each item"),
    Key("bins", type="whole", low=1, high=1000, default=20, doc="the histograms' bins"),
    Key("workers", type="whole", low=0, high=1024, default=0, doc="local worker processes (0: one per CPU; 1: this "
        "process)"),
    Key("chunk", type="whole", low=0, high=100_000, default=0, doc="samples per task (0: chosen from the count)"),
    Key("executor", type="text", default="processes", doc="processes (the local pool) or a Dask scheduler's "
        "address (tcp://host:port)"),
    Key("samples_file", type="text", doc="the CSV of samples, streamed as they finish (relative to the case's folder)"),
), doc="MAESTRO mode 4: the mission flown with sampled injection and execution errors (the events of KMONTE), "
       "the statistics of every fuel and Delta-v item, the probability of staying within the fuel, histograms; "
       "BELL's linear expectation of the second midcourse.",
    owner="wb-builtin", manual="CR-132910 l. 4987-5120, 2193-2325",
    template="{kmonte: 2, samples: 50, sigma_position: [10 km, 10 km, 10 km], sigma_velocity: [1 m/s, 1 m/s, 1 m/s]}",
    check=_check)


class SampleCoast(Coast):
    """The case's coast flown from a sample's state: ``state`` (r, v, m at ``t_exec``) replaces
    the state flown from the case's start when the midcourse is solved."""

    state = None

    def execution_state(self):
        return np.array(self.state, float) if self.state is not None else super().execution_state()


@dataclass(frozen=True)
class Anchor:
    """What every sample shares (picklable): the anchor's start state and midcourse results."""

    y0: np.ndarray  # r, v, m at the case's start
    times: tuple  # the midcourse times (0, 1 or 2)
    dv1: np.ndarray | None = None
    g1: np.ndarray | None = None
    g2: np.ndarray | None = None


@dataclass(frozen=True)
class Job:
    token: str
    case: object
    registry: object  # None: the installed plugins
    spec: dict  # the midcourse section for the samples (no partials regenerated, no JET)
    mc: dict  # the montecarlo section
    anchor: Anchor
    parent: int | None = None


def constraint_errors(coast: Coast, spec: dict, y_exec):
    """Psi(DV) of the law's constraints for an impulse at ``coast.t_exec`` from ``y_exec`` (as
    :func:`midcourse.solve` forms them): desired minus achieved B.T, B.R and the third."""
    third = THIRD[spec["law"]]

    def psi(dv):
        got = coast.arrive(y_exec, np.asarray(dv, float))
        if got is None:
            return np.full(3, math.nan)
        m = measures(spec, coast.mu_t, *got)
        return np.array([m["desired_b_t"] - m["b_t"], m["desired_b_r"] - m["b_r"], spec[third] - m[third]])

    return psi


def anchor_of(case, registry, spec: dict, mc: dict) -> tuple[Anchor, dict, dict]:
    """The anchor trajectory's midcourse(s) (MONTE's flow chart A): the first correction and
    its partials at TMC1, and the partials at TMC2 about the once-corrected anchor. Returns
    (anchor, the samples' midcourse spec, the anchor's block)."""
    from workbench import guidance

    coast = SampleCoast(case, registry, spec)
    y0 = coast.state_at(0.0)
    k = abs(mc["kmonte"])
    times = () if k == 1 else (coast.t_exec,) if k == 2 else (coast.t_exec, mc["second_time"])
    if len(times) == 2 and not times[1] > times[0]:
        raise ValueError(f"second_time ({times[1]:g} s) must come after the first midcourse ({times[0]:g} s)")
    out = {"times": list(times), "flights": 0}
    sample_spec = dict(spec, ngropt=0, jet=False, verify=False, scan_count=1, staged=False)
    dv1 = g1 = g2 = None
    if times:
        one = solve(coast, dict(spec))
        if not one["converged"] or one["partials"] is None:
            raise ValueError(f"the anchor's midcourse at {times[0]:g} s did not converge: {one['message']}")
        dv1, g1 = np.array(one["dv"]), np.array(one["partials"])
        if spec["flight_time"] is None:  # the arrival time FTA holds the samples to: the anchor's
            sample_spec["flight_time"] = one["achieved"]["flight_time"]
        if spec["law"] == "minimum-total-fuel":  # MINTF's search once, on the anchor: the samples
            sample_spec.update(law="fixed-time-of-arrival",  # are re-targeted to its flight time by FTA
                               flight_time=one["achieved"]["flight_time"])
        out["first"] = {"dv": vec(dv1), "dv_size": one["dv_size"], "trials": one["trials"], "fuel": one["fuel"],
                        "achieved": one["achieved"], "post": one["post"], "partials": one["partials"]}
    if len(times) == 2 or (times and mc["second_time"] is not None):
        t2 = mc["second_time"]
        y1 = coast.state_at(times[0])
        y1[3:6] += dv1
        y1[6] -= fuel(y1[6], float(np.linalg.norm(dv1)), spec["isp"])
        y2 = coast.state_at(t2, y1, times[0])
        coast.t_exec = t2
        psi = constraint_errors(coast, sample_spec, y2)
        p0 = psi(np.zeros(3))
        g2 = guidance.partials(psi, np.zeros(3), p0, spec["dink"])
        out["second"] = {"time": t2, "psi": vec(p0), "partials": [vec(r) for r in g2], "mass": float(y2[6])}
    out["flights"] = coast.flights
    return Anchor(y0, times, dv1, g1, g2), sample_spec, out


def bell_block(spec: dict, mc: dict, anchor: Anchor, block: dict) -> dict | None:
    """BELL on the anchor's first midcourse: the constraint dispersion its execution errors
    cause and, with TMC2, the expected second correction (SI)."""
    from workbench import dispersions as dp

    if anchor.dv1 is None:
        return None
    rows = 2 if spec["law"] == "minimum-fuel" else 3
    b = dp.bell(anchor.g1[:rows], anchor.dv1, mc["sigma_magnitude"], mc["sigma_pointing"], mc["level"],
                mc["resolution"])
    out = {"level": mc["level"], "prx": dp.prx(mc["level"]), "constraints": ["b_t", "b_r", THIRD[spec["law"]]][:rows],
           "sigma": vec(b.sigma), "at_level": vec(b.at_level), "burn_covariance": [vec(r) for r in b.burn_covariance]}
    if anchor.g2 is not None:
        law = spec["law"] if spec["law"] != "minimum-total-fuel" else "fixed-time-of-arrival"  # as the samples
        s2 = dp.second_midcourse(anchor.g1, anchor.g2, law, b.burn_covariance, mc["level"])
        mass = block["second"]["mass"]
        out.update(second_time=mc["second_time"], map=[vec(r) for r in s2.map],
                   second_covariance=[vec(r) for r in s2.covariance], expected_second_dv=s2.expected,
                   expected_second_dv_at_level=s2.at_level, expected_second_fuel=fuel(mass, s2.at_level, spec["isp"]))
    return out


# --- one sample, in any worker -------------------------------------------------------------------
_BUILT: dict = {}
_KEEP = 8


def _coast(job: Job) -> SampleCoast:
    key = (job.token, threading.get_ident())
    got = _BUILT.get(key)
    if got is None:
        from workbench.registry import default_registry

        while len(_BUILT) >= _KEEP:
            _BUILT.pop(next(iter(_BUILT)))
        got = _BUILT[key] = SampleCoast(job.case, job.registry or default_registry(), dict(job.spec))
    return got


def failed_record(task, reason: str) -> dict:
    return {"index": task.index, "status": "failed", "message": reason, "success": False, "within_fuel": False,
            "within_attitude_fuel": False, "captured": False}


def simulate_chunk(job: Job, tasks: list) -> list[dict]:
    """The samples ``tasks`` (a pure function of its picklable arguments, on any executor)."""
    if job.parent is not None:
        from workbench.runners.workers import become_worker

        become_worker(job.parent)
    coast = _coast(job)
    out = []
    for task in tasks:
        try:
            out.append(simulate(coast, job, task))
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            out.append(failed_record(task, f"{type(exc).__name__}: {exc}"))
    return out


def _angle(a, b) -> float:
    c = float(a @ b) / (float(np.linalg.norm(a)) * float(np.linalg.norm(b)))
    return math.acos(max(-1.0, min(1.0, c)))


def simulate(coast: SampleCoast, job: Job, task) -> dict:
    """One sample: the errant injection, the KMONTE events with execution errors, the retro
    and the trim; its record (SI)."""
    from workbench import dispersions as dp, retro, trim

    spec, mc, anchor = job.spec, job.mc, job.anchor
    rec = {"index": task.index, "status": "ok", "message": ""}
    flights = coast.flights
    rec.update(zip(("dx", "dy", "dz", "dvx", "dvy", "dvz"), map(float, task.state_error)))
    y = np.array(anchor.y0, float)
    y[:6] += task.state_error
    mass0 = float(y[6])
    t = 0.0
    burns, total_dv = [], 0.0
    for k, t_k in enumerate(anchor.times):
        y = coast.state_at(t_k, y, t)
        t = t_k
        n = k + 1
        if k == 0 and mc["kmonte"] < 0:
            dv, trials, ok = np.array(anchor.dv1), 0, True
        else:
            coast.t_exec, coast.state = t_k, y
            start = (anchor.dv1, anchor.g1) if k == 0 else (np.zeros(3), anchor.g2)
            one = solve(coast, dict(spec), start=start)
            dv, trials, ok = np.array(one["dv"]), one["trials"], one["converged"]
        done = dp.executed_burn(dv, mc["sigma_magnitude"], mc["sigma_pointing"], task.normals[k], task.uniforms[k],
                                mc["resolution"])
        size = float(np.linalg.norm(done))
        rec.update({f"dv{n}": float(np.linalg.norm(dv)), f"dv{n}_executed": size, f"fuel{n}": fuel(y[6], size, spec["isp"]),
                    f"trials{n}": trials, f"converged{n}": ok})
        if k == 0:
            rec.update(zip(("d_dv1_x", "d_dv1_y", "d_dv1_z"), map(float, done - dv)))
        else:
            rec.update(zip(("dv2_x", "dv2_y", "dv2_z"), map(float, dv)))
        y[3:6] += done
        y[6] -= rec[f"fuel{n}"]
        total_dv += size
        if size > 0.0:
            burns.append(done)
    rec["midcourse_dv"] = total_dv
    rec["midcourse_fuel"] = mass0 - float(y[6])
    got = coast.arrive(y, np.zeros(3), t)
    if got is None:
        rec.update(failed_record(task, "the sample does not reach closest approach within the stage's duration"))
        return rec
    rel, v_rel, t_ca = got
    m = measures(spec, coast.mu_t, rel, v_rel, t_ca)
    rec.update(closest_approach=m["radius_at_closest_approach"], inclination=m["inclination"], flight_time=t_ca)
    retro_dv, _, after = retro.retro_dv(total_dv, mass0, spec["isp"], spec["isp_retro"], spec["retro_fuel"])
    command = -retro_dv * v_rel / float(np.linalg.norm(v_rel))
    fired = dp.executed_burn(command, mc["sigma_magnitude_retro"], mc["sigma_pointing_retro"], task.normals[2],
                             0.0, 0.0)
    burns.append(fired)
    o = retro.orbit_of(coast.mu_t, rel, v_rel + fired)
    rec.update(retro_dv=retro_dv, retro_dv_executed=float(np.linalg.norm(fired)), captured=bool(o.captured),
               orbit_e=o.e, orbit_periapsis=o.r_p, orbit_apoapsis=o.r_a if math.isfinite(o.r_a) else None)
    if o.captured:
        trim_dv = trim.hohmann(coast.mu_t, o.p, o.e, o.inc, o.argp, spec["radius"], spec["inclination"]).total
        trim_fuel = fuel(after - spec["drop"], trim_dv, spec["isp"])
    else:
        trim_dv = trim_fuel = math.inf
    angle = sum(_angle(a, b) for a, b in zip(burns, burns[1:]))
    att = mc["attitude_rate"] * angle
    corr = rec["midcourse_fuel"] + trim_fuel
    rec.update(trim_dv=trim_dv if math.isfinite(trim_dv) else None,
               trim_fuel=trim_fuel if math.isfinite(trim_fuel) else None,
               correction_fuel=corr if math.isfinite(corr) else None, attitude_angle=angle, attitude_fuel=att,
               within_fuel=bool(o.captured and corr <= mc["fuel_available"]),
               within_attitude_fuel=bool(att <= mc["attitude_fuel"]))
    rec["success"] = rec["within_fuel"] and rec["within_attitude_fuel"]
    rec["flights"] = coast.flights - flights
    rec["pid"] = os.getpid()  # the process that simulated it (not a column: it differs run to run)
    return rec


# --- the study ----------------------------------------------------------------------------------
def covariance_of(mc: dict, r, v) -> np.ndarray:
    """The injection covariance in the case's inertial frame (COVERT for the local tangent plane)."""
    from workbench import dispersions as dp

    if mc["covariance"] is not None:
        c = dp.covariance_from_terms(mc["covariance"])
    elif mc["sigma_position"] is not None:
        c = np.diag(np.r_[mc["sigma_position"], mc["sigma_velocity"]] ** 2)
    else:
        c = np.zeros((6, 6))
    return dp.inertial_covariance(c, r, v) if mc["frame"] == "local-tangent-plane" else c


def statistics(records: list, mc: dict) -> dict:
    """Per item: summary and histogram over the simulated samples; the probabilities."""
    from workbench import montecarlo as mcs

    ok = [r for r in records if r["status"] == "ok"]
    items = {}
    for col, title, _, _ in ITEMS:
        values = []
        for r in ok:
            v = r.get(col)
            if v is None:  # no trim for an orbit not captured: infinite; an event not flown: absent
                if col not in MISSING_IS_INFINITE:
                    continue
                v = math.inf
            values.append(v)
        if values:
            items[col] = dict(mcs.summary(values, mc["percentiles"]), title=title,
                              histogram=mcs.histogram(values, mc["bins"]))
    lvl = mc["level"]
    probs = {key: mcs.probability([bool(r.get(key)) for r in records], lvl)
             for key in ("success", "within_fuel", "within_attitude_fuel", "captured")}
    return {"items": items, "probabilities": probs}


def report_lines(block: dict) -> list[str]:
    """The printed statistics: a table of the items, the probabilities, BELL and histograms."""
    from workbench import montecarlo as mcs

    lines = ["", f"Monte Carlo: {block['simulated']} of {block['samples']} samples, kmonte {block['kmonte']}, "
             f"seed {block['seed']}, {block['failed']} failed"]
    pct = list(block["percentiles"])
    head = f"  {'item':<28} {'unit':<5} {'mean':>10} {'std':>10}" + "".join(f" {'P' + format(p, 'g'):>10}" for p in pct)
    lines.append(head)
    scale = {c: (s, u) for c, _, s, u in ITEMS}
    for col, st in block["items"].items():
        s, u = scale[col]
        if st["n"] == 0:
            continue
        lines.append(f"  {st['title']:<28} {u:<5} {st['mean'] / s:>10.5g} {st['std'] / s:>10.4g}"
                     + "".join(f" {st['percentiles'][format(p, 'g')] / s:>10.5g}" for p in pct))
    for key, label in (("within_fuel", f"captured, correction fuel <= {block['fuel_available']:g} kg (FTOT)"),
                       ("within_attitude_fuel", f"attitude fuel <= {block['attitude_fuel']:g} kg (ATFULA)"),
                       ("success", "both (mission success)")):
        p = block["probabilities"][key]
        if p["p"] is not None:
            lo, hi = p["interval"]
            lines.append(f"  P({label}) = {p['p']:.4f}  [{lo:.4f}, {hi:.4f}] at {p['level']:g} %")
    bell = block.get("bell")
    if bell and "expected_second_dv" in bell:
        mc2 = block["items"].get("dv2")
        rms = f"; samples' rms {mc2['rms']:.4f} m/s" if mc2 and "rms" in mc2 else ""
        lines.append(f"  BELL: expected second midcourse {bell['expected_second_dv']:.4f} m/s (1-sigma), "
                     f"{bell['expected_second_dv_at_level']:.4f} m/s at {bell['level']:g} %{rms}")
    for col in PRINTED:
        if col in block["items"] and block["items"][col]["n"]:
            s, u = scale[col]
            lines += mcs.text_histogram(f"  histogram of the {block['items'][col]['title']}",
                                        block["items"][col]["histogram"], s, u)
    return lines


class MonteCarloMode:
    """MAESTRO mode 4 on the case's translunar coast."""

    description = ("Monte Carlo simulation (MAESTRO mode 4): the mission with sampled injection and execution "
                   "errors, statistics of fuel and Delta-v, the probability of staying within the fuel")
    options = ()
    section = SECTION

    def applies(self, case) -> bool:
        return "montecarlo" in case.sections and "midcourse" in case.sections and case.structure == "trajectory"

    def run(self, case, registry, observer=None, should_stop=None):
        from pathlib import Path

        from workbench import montecarlo as mcs
        from workbench.registry import default_registry
        from workbench.runners.result import SweepNote

        t0 = time.perf_counter()
        spec, mc = dict(case.sections["midcourse"]), dict(case.sections["montecarlo"])

        def done(status, message, block, records=()):
            res = mcs.MonteCarloResult(status=status, message=message, case_name=case.name, case_file=case.file,
                                       mode="montecarlo", wall_s=time.perf_counter() - t0, block=block,
                                       samples=list(records), columns=list(COLUMNS),
                                       lines=report_lines(block) if "items" in block else [],
                                       histograms=[(c, block["items"][c]["title"], block["items"][c]["histogram"], s, u)
                                                   for c, _, s, u in ITEMS if c in block.get("items", {}) and c in PLOTTED])
            res.trajectories = block.get("anchor", {}).get("flights", 0) + sum(r.get("flights") or 0 for r in records)
            res.figures = res.histogram_figures()
            return res

        try:
            anchor, sample_spec, anchor_block = anchor_of(case, registry, spec, mc)
        except ValueError as exc:
            return done("failed", f"montecarlo: {exc}", {})
        cov = covariance_of(mc, anchor.y0[:3], anchor.y0[3:6])
        tasks = mcs.draw(cov, mc["samples"], mc["seed"])
        job = Job(uuid.uuid4().hex, case, None if registry is default_registry() else registry, sample_spec, mc, anchor)
        chunks = len(mcs.chunked(tasks, mc["chunk"] or 1))
        try:
            executor, close, workers = mcs.executor_of(mc["executor"], mc["workers"], chunks)
        except Exception as exc:  # noqa: BLE001 - a cluster that cannot be reached: the reason
            return done("failed", f"montecarlo: {exc}", {"anchor": anchor_block})
        if workers > 1:
            job = Job(job.token, job.case, job.registry, job.spec, job.mc, job.anchor, os.getpid())
        stream = None
        if mc["samples_file"]:
            base = Path(case.file).parent if case.file else Path.cwd()
            stream = mcs.SampleStream(base / mc["samples_file"], list(COLUMNS))
        count = [0]

        def on_chunk(records):
            if stream is not None:
                stream.write(records)
            count[0] += len(records)
            if observer:
                observer(SweepNote(f"MONTE CARLO: {count[0]} of {len(tasks)} samples"))

        try:
            records, status, message = mcs.run_samples(simulate_chunk, job, tasks, executor, should_stop, on_chunk,
                                                       mc["chunk"], workers, failed_record)
        finally:
            close()
            if stream is not None:
                stream.close()
        block = self.block(spec, mc, anchor, anchor_block, records, cov)
        ok = block["simulated"] - block["failed"]
        p = block["probabilities"]["success"]
        text = (f"montecarlo kmonte {mc['kmonte']}: {block['simulated']} of {len(tasks)} samples ({block['failed']} "
                f"failed); P(within fuel) {p['p'] if p['p'] is not None else math.nan:.4f}")
        if status != "completed":
            text = f"{text}; {message}: the {len(records)} samples simulated are kept"
        if status == "completed" and ok == 0:
            status = "failed"
        return done(status, text, block, records)

    @staticmethod
    def block(spec, mc, anchor, anchor_block, records, cov) -> dict:
        stats = statistics(records, mc)
        items = stats["items"]
        if "dv2" in items and items["dv2"]["n"]:  # BELL's figure is an rms: the samples' rms beside it
            v = np.array([r["dv2"] for r in records if r.get("dv2") is not None])
            items["dv2"]["rms"] = float(np.sqrt(np.mean(v * v)))
        block = {
            "kmonte": mc["kmonte"], "samples": mc["samples"], "seed": mc["seed"], "simulated": len(records),
            "failed": sum(r["status"] != "ok" for r in records), "generator": "numpy PCG64",
            "frame": mc["frame"], "covariance": [vec(r) for r in cov],
            "execution_errors": {k: mc[k] for k in ("sigma_magnitude", "sigma_pointing", "sigma_magnitude_retro",
                                                    "sigma_pointing_retro", "resolution")},
            "fuel_available": mc["fuel_available"], "attitude_fuel": mc["attitude_fuel"],
            "attitude_rate": mc["attitude_rate"], "percentiles": list(mc["percentiles"]),
            "anchor": anchor_block, "items": items, "probabilities": stats["probabilities"],
            "bell": bell_block(spec, mc, anchor, anchor_block),
            "sample_columns": list(COLUMNS), "samples_list": [[r.get(c) for c in COLUMNS] for r in records],
            "units": "SI: m, m/s, s, kg, rad",
        }
        return block
