"""Flying a case: initial state from the inputs, stages, events, sensitivities.

:class:`FlightModel` is built once from a case: the plugins are asked for their
contributions and each stage's dynamics is generated and compiled
(:mod:`workbench.dynamics.compose`). :meth:`FlightModel.fly` integrates one trajectory for
a set of input values (quantity name -> SI value), optionally with the sensitivity columns
d y / d x_j of chosen inputs (NBODY's integrated partials). The integration runs in the
integrator plugin (compiled); Python is re-entered at stage ends and stop events only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from .. import quantities as Q
from ..case.model import Case
from ..constants import G0
from ..dynamics.compose import Composer, StageView
from ..errors import WorkbenchError
from ..kernels import jit
from ..kernels import layout as L
from ..kernels.events import record as write_record
from ..kernels.layout import IC, ILC, ILM, ILR, ILV, IM, IMD, IR, IV, NY
from ..registry import Registry, default_registry
from . import earth_fixed, electric_vehicle, vehicle_mass
from .segment import STATUS_TEXT, RecordBuffer, Segment

jit.materialize()  # a flight compiles (or loads from the cache) the deferred kernels first

@dataclass
class StageSummary:
    index: int
    t_start: float
    t_end: float
    m_start: float
    m_end: float
    c: float
    beta: float = 0.0  # the stage's out-of-plane thrust angle, rad (printed BETA)

    @property
    def delta_v(self) -> float:
        """Ideal velocity increment c ln(m_start/m_end) (the printed DELV)."""
        return self.c * math.log(self.m_start / self.m_end) if self.m_end > 0 else math.inf

    @property
    def mass_ratio(self) -> float:
        return self.m_end / self.m_start


@dataclass
class Flight:
    """One integrated trajectory: the records of every stage with their discrete states.

    Quantities are read by name (:meth:`value` at the end, :meth:`series` over the records,
    :meth:`value_at` at one record), through the compiled kernels of the catalogue and the
    stage whose record it is."""

    ok: bool
    message: str
    t: np.ndarray  # record times, s
    y: np.ndarray  # record states (n, NY)
    d: np.ndarray  # record discrete states (n, nd), each in its stage's layout
    kind: np.ndarray  # record kinds, kernels.layout.REC_*
    event: np.ndarray  # the stage event of a REC_EVENT record (index into its stage's events)
    step: np.ndarray  # accepted steps at the record
    cuts: np.ndarray  # rejected steps at the record
    h: np.ndarray  # the step that ended at the record, s
    stage_of: np.ndarray  # index (0-based) of the stage of each record
    stages: list[StageSummary]
    params: list[np.ndarray]  # parameter vector per stage
    dynamics: list[StageView]  # the stages' dynamics as the records need them
    sens: np.ndarray | None  # (NY, k) d y_final / d x at the end of the flight
    sens_names: tuple[str, ...]
    switches: int
    steps: int
    cutbacks: int
    rhs_evaluations: int
    events: list[tuple[float, str]] = field(default_factory=list)  # the case's events: (t, quantity)
    tankage_factor: float = 0.0  # k_t, eq. (9)
    structure_factor: float = 0.0  # k_s, eq. (10), engine specific weights included
    launch: dict | None = None  # earth_fixed.* inputs (SI) of an Earth-fixed start
    electric: "electric_vehicle.ElectricSummary | None" = None  # the electric-spacecraft numbers
    arrival_speed: float = 0.0  # v_s,a of an analytic capture (eq. (63)): V~ of eq. (62) at arrival
    inputs: dict = field(default_factory=dict)  # the inputs flown (SI, by quantity name)
    liftoff_pressure: float = 0.0  # sea-level pressure of an Earth-fixed start (T/W of eq. (22)), Pa
    # sphere-of-influence origin shifts: the parameter vector of each segment (params[k] is
    # segment k's; without shifts a segment is a stage), the segment of each record, its centre
    param_of: np.ndarray | None = None
    centers: list[str] = field(default_factory=list)  # the central body of each segment
    shifts: list[tuple[float, str, str]] = field(default_factory=list)  # (t, from, to)
    epoch: float | None = None  # departure epoch, TDB s past J2000 (None: no calendar)
    mode_switches: list[tuple[float, str]] = field(default_factory=list)  # orbit elements: (t, new mode)
    bvp_record: int = 0  # the record where the boundary-value problem (the costates) starts
    sens_start: np.ndarray | None = None  # (NY, k) d y / d x there

    def params_at(self, i: int) -> np.ndarray:
        """The parameter vector record i was integrated with."""
        if self.param_of is not None:
            return self.params[int(self.param_of[i])]
        return self.params[min(int(self.stage_of[i]), len(self.params) - 1)]

    def center_at(self, i: int) -> str:
        """The central body of record i (the case's, or the one an origin shift moved to)."""
        if self.param_of is not None and self.centers:
            return self.centers[int(self.param_of[i])]
        return self.centers[0] if self.centers else ""

    @property
    def final_center(self) -> str:
        return self.center_at(len(self.t) - 1)

    @property
    def final_t(self) -> float:
        return float(self.t[-1])

    @property
    def final_y(self) -> np.ndarray:
        return self.y[-1]

    @property
    def final_theta(self) -> float:
        return self.value("theta")

    @property
    def initial_mass(self) -> float:
        return float(self.y[0, IM])

    @property
    def final_mass(self) -> float:
        return float(self.y[-1, IM])

    @property
    def delta_v(self) -> float:
        return sum(s.delta_v for s in self.stages)

    @property
    def payload_ratio(self) -> float:
        """m_n/m_ref of eq. (15) with the electric-spacecraft model; otherwise m_n/m0 of
        :mod:`workbench.engine.vehicle_mass` (m_f/m0 without k_t, k_s)."""
        if self.electric is not None:
            return self.electric.payload_ratio
        burnt = sum(s.m_start - s.m_end for s in self.stages)
        return vehicle_mass.payload_ratio(self.initial_mass, self.final_mass, burnt,
                                          self.tankage_factor, self.structure_factor)

    # -- quantities by name ---------------------------------------------------------------
    def _point(self, i: int):
        """(t, y, p, d, dynamics) of record i in its stage's layout."""
        k = min(int(self.stage_of[i]), len(self.dynamics) - 1)
        dyn = self.dynamics[k]
        return float(self.t[i]), np.ascontiguousarray(self.y[i]), self.params_at(i), \
            np.ascontiguousarray(self.d[i, :dyn.n_d]), dyn

    def value_at(self, i: int, name: str) -> float:
        """A trajectory quantity at record i (SI; NaN where its plugin is not in the stage)."""
        q = Q.get(name)
        if q.kind != "state":
            raise KeyError(f"{name} is not a trajectory quantity")
        t, y, p, d, dyn = self._point(i)
        return dyn.quantity(q, t, y, p, d)

    def values_at(self, i: int, names) -> dict[str, float]:
        """Several trajectory quantities at record i (one stage summary for all)."""
        t, y, p, d, dyn = self._point(i)
        c = dyn.summary(t, y, p, d)
        return {n: dyn.quantity(Q.get(n), t, y, p, d, c) for n in names}

    def series(self, name: str) -> np.ndarray:
        """A trajectory quantity at every record (SI)."""
        q = Q.get(name)
        if q.kind != "state":
            raise KeyError(f"{name} is not a trajectory quantity")
        out = np.empty(len(self.t))
        for i in range(len(self.t)):
            t, y, p, d, dyn = self._point(i)
            out[i] = dyn.quantity(q, t, y, p, d)
        return out

    def event_slot(self, i: int):
        """The stage event of record i (its name, tag, kind), None if it is not an event."""
        if int(self.kind[i]) != L.REC_EVENT or not self.dynamics:
            return None
        k = min(int(self.stage_of[i]), len(self.dynamics) - 1)
        return self.dynamics[k].events[int(self.event[i])]

    def event_records(self, tag: str) -> np.ndarray:
        """Indices of the records of the located events with ``tag`` (``engine-switch``,
        ``fixed-angle``, ``power-zone``, ``table-break``, ``user``, ...)."""
        return np.array([i for i in np.flatnonzero(self.kind == L.REC_EVENT)
                         if self.event_slot(i).tag == tag], dtype=np.int64)

    def event_times(self, tag: str) -> np.ndarray:
        """Times (s) of the located events with ``tag``."""
        return self.t[self.event_records(tag)]

    def value(self, name: str) -> float:
        """An output quantity at the end of the flight (SI)."""
        q = Q.get(name)
        if q.kind == "vehicle":
            return float(q.evaluate(self))
        if q.kind != "state":
            raise KeyError(f"{name} is not an output quantity")
        t, y, p, d, dyn = self._point(len(self.t) - 1)
        return dyn.quantity(q, t, self._arrival_y(q.name, y), p, d)

    def _arrival_y(self, name: str, y: np.ndarray) -> np.ndarray:
        """The final state as quantity ``name`` sees it: with an analytic capture, v, gamma
        and the velocity components are those of the modified velocity of eq. (62)."""
        if self.arrival_speed and name in electric_vehicle.MODIFIED_AT_ARRIVAL:
            return electric_vehicle.modified_arrival_state(y, self.arrival_speed)
        return y

    def gradient(self, name: str) -> np.ndarray | None:
        """d(quantity)/d(final state): the quantity's own gradient kernel, or central
        differences of its value; None for quantities that are not functions of the final
        state alone (vehicle quantities, the flight time)."""
        q = Q.get(name)
        if q.kind != "state" or q.time_like:
            return None
        t, y, p, d, dyn = self._point(len(self.t) - 1)
        if q.decl.gradient is not None and not (self.arrival_speed and name in electric_vehicle.MODIFIED_AT_ARRIVAL):
            c = dyn.summary(t, y, p, d)
            o, od = dyn.offsets(q.decl)
            svc = [dyn.service_value(q.decl, n, t, y, p) for n in q.decl.services]
            g = np.zeros(NY)
            q.decl.gradient(t, y, c, p, o, d, od, *svc, g)
            return g
        y = y.copy()
        g = np.zeros(NY)
        for i in range(NY):
            h = 1e-7 * max(abs(y[i]), _group_norm(y, i), 1e-300)
            y0 = y[i]
            y[i] = y0 + h
            fp = dyn.quantity(q, t, self._arrival_y(q.name, y), p, d)
            y[i] = y0 - h
            fm = dyn.quantity(q, t, self._arrival_y(q.name, y), p, d)
            y[i] = y0
            g[i] = (fp - fm) / (2 * h)
        return g


def _failed(message: str) -> Flight:
    """A flight that could not start (no records beyond an empty state)."""
    z = np.zeros(1, dtype=np.int64)
    return Flight(ok=False, message=message, t=np.zeros(1), y=np.zeros((1, NY)), d=np.zeros((1, 2), dtype=np.int64),
                  kind=z, event=z - 1, step=z, cuts=z, h=np.zeros(1), stage_of=z, stages=[], params=[],
                  dynamics=[], sens=None, sens_names=(), switches=0, steps=0, cutbacks=0, rhs_evaluations=0)


def travel_angle_3d(y: np.ndarray) -> None:
    """Eq. (68b) at departure, in place: (Lambda x V + Lambda_r x R) = 0 fixes lambda_3,
    lambda_5, lambda_6 (NOPT 7 in 3-D, l. 673); its z row is the 2-D eq. (68a).

    Linear in (lambda_3, lambda_5, lambda_6); the matrix has determinant -x h_z, so the
    departure must be off the y-z plane with an in-plane angular momentum h_z != 0."""
    x, yy, z = y[IR:IR + 3]
    vx, vy, vz = y[IV:IV + 3]
    l1, l2 = y[ILV], y[ILV + 1]
    l4 = y[ILR]
    M = np.array([[-vy, z, -yy], [vx, 0.0, x], [0.0, -x, 0.0]])
    rhs_ = np.array([-l2 * vz, l1 * vz + l4 * z, -(l1 * vy - l2 * vx + l4 * yy)])
    if abs(np.linalg.det(M)) < 1e-12 * max(abs(x), 1.0) * max(abs(x * vy - yy * vx), 1.0):
        raise WorkbenchError("eq. (68b) cannot fix lambda_3, lambda_5, lambda_6 at this departure "
                             "(x = 0 or no angular momentum about z)")
    y[ILV + 2], y[ILR + 1], y[ILR + 2] = np.linalg.solve(M, rhs_)


def _next_print(t: float, dt: float) -> float:
    """The next point of the printout grid t = n DELMAX after t (NBODY's grid runs from
    t = 0 across stages and interrupts: Example 4 prints at 100, 200, 300 s, l. 2599-2633)."""
    if dt <= 0.0:
        return 0.0
    return (math.floor(t / dt * (1.0 + 1e-12)) + 1.0) * dt


def _group_norm(y, i):
    if i in (IM, ILM, IC, IMD, ILC):
        return abs(y[i])
    g = (i // 3) * 3 if i < 6 else (ILV if i < ILR else ILR)
    return float(np.sqrt(y[g] ** 2 + y[g + 1] ** 2 + y[g + 2] ** 2))


#: the most records a flight may grow its buffer to (about 0.25 GB per million points)
MAX_RECORDS = 1_000_000
#: tags of plugin stop events that end a flight normally (MAESTRO's KCRASH 2, KHIGH)
REGULAR_STOPS = ("closest-approach", "farthest-approach")


class FlightModel:
    """A case made ready to fly: plugins instantiated, each stage's dynamics compiled."""

    def __init__(self, case: Case, registry: Registry | None = None, optimum_angle: bool = False):
        registry = registry or default_registry()
        self.case = case
        self.optimum_angle = optimum_angle  # NOPT 3, 5, 7: eq. (68a)/(79) at departure
        self.composer = Composer(case, registry)
        self.dynamics = [self.composer.stage(st) for st in case.stages]
        integ_cls = registry.get("integrators", case.integrator.name)
        self.integrator = integ_cls(**case.integrator.options)
        self.records = RecordBuffer(nd=max(d.n_d for d in self.dynamics))
        self._views = [d.view for d in self.dynamics]
        # per stage and event: (case event index or -1, 1 for an engine switch)
        self._event_info = [[(e.user, 1 if e.tag == "engine-switch" else 0) for e in d.structure.events]
                            for d in self.dynamics]
        # NBVP: the costates (LAMDA or the alternative set) start with the first optimal stage,
        # or at the stage level1.nbvp names (l. 1500)
        self.costate_stage = next((s.index for s in case.stages if s.steering == "optimal"), 1)
        if case.level1 is not None and case.level1.nbvp:
            self.costate_stage = case.level1.nbvp
        # NBODY's electric spacecraft (power, launch, spiral, capture, mass budget)
        self.electric = electric_vehicle.ElectricVehicle(case) if case.electric is not None else None
        self._atmosphere = self.composer.atmosphere_plugin()
        self.ephemeris = self.composer.ephemeris  # model.ephemeris (EPHEM starts, targets, n-body)

    # -- inputs -> compiled data ------------------------------------------------------
    def stage_params(self, i: int, inputs: Mapping[str, float] | None = None,
                     y0: np.ndarray | None = None) -> np.ndarray:
        """Stage i's parameter vector for these inputs (its entry state fixes the mass floor)."""
        inputs = self.case.inputs if inputs is None else inputs
        y0 = np.zeros(NY) if y0 is None else y0
        return self.dynamics[i - 1].pack(inputs, y0)

    def pressure(self, altitude: float) -> float:
        """Ambient pressure of the case's atmosphere (Pa; 0 without one)."""
        if self._atmosphere is None:
            return 0.0
        return float(self._atmosphere.state(altitude)[1])

    def environment(self, inputs: Mapping[str, float]) -> earth_fixed.Environment:
        """The central body, oblateness and atmosphere for the launch-site formulas."""
        head = {"mu": 0.0, "radius": 0.0, "omega": 0.0}
        for c in self.dynamics[0].header_from:
            head.update(c.header(inputs) or {})
        j2 = self.composer.force_option("oblate-earth", "j2", inputs)
        ae = self.composer.force_option("oblate-earth", "radius", inputs) or 0.0
        return earth_fixed.Environment(head["mu"], head["radius"], head["omega"], j2, ae,
                                       self.pressure if self._atmosphere is not None else None,
                                       inputs.get("stage[1].exit_area", 0.0))

    def _thrust(self, i: int, inputs: Mapping[str, float], m_start: float,
                y: np.ndarray | None = None) -> tuple[float, float]:
        """Exhaust speed c and flow rate mdot0 (< 0) of stage i, eqs. (6) and (22).

        Eq. (22) adds the back-pressure loss p A_e to the thrust-to-weight ratio, with p the
        ambient pressure at the stage start ``y``; at an Earth-fixed lift-off (``y`` None)
        the sea-level pressure, which reproduces Example 4's PFLOW = 6854.8022 kg/s.
        """
        st = self.case.stages[i - 1]
        c = inputs[f"stage[{i}].isp"] * G0
        if st.thrust_input == "flow_rate":
            md0 = -inputs[f"stage[{i}].flow_rate"]
        elif st.thrust_input == "power":
            md0 = self.electric.flow_rate(inputs, c)  # eq. (7) with eta of eq. (4)
        elif st.thrust_input == "thrust_to_weight":
            area = inputs.get(f"stage[{i}].exit_area", 0.0)
            p_ae = 0.0
            if area and self._atmosphere is not None:
                alt = 0.0 if y is None else float(np.linalg.norm(y[IR:IR + 3])) - self.environment(inputs).radius
                p_ae = self.pressure(alt) * area
            md0 = -(inputs[f"stage[{i}].thrust_to_weight"] * m_start * G0 + p_ae) / c  # eqs. (6), (22)
        else:
            md0 = 0.0
        return c, md0

    def initial_state(self, inputs: Mapping[str, float]) -> np.ndarray:
        """The state block where the integration starts (SI): at departure, or at the end
        of the vertical rise of an Earth-fixed start (:meth:`departure`). With an analytic
        launch V0 gains v_s,d along the initial primer, eq. (58) (ValueError if v_l does not
        reach the sphere of influence, eq. (59))."""
        inputs = self._complete(inputs)
        y = np.zeros(NY)
        m0 = inputs["stage[1].mass"]
        if self.case.initial_form == "earth-fixed":
            y[IC], y[IMD] = self._thrust(1, inputs, m0)
            d = self.departure(inputs, y[IC], y[IMD])
            y[IR:IR + 3], y[IV:IV + 3], y[IM] = d.R, d.V, d.mass
        else:
            if self.case.initial_form == "elements":  # MODEI = -1, 1: eqs. (113)-(118)
                from ..kernels.elements import to_cartesian

                mu = self.environment(inputs).mu
                y[IR:IV + 3] = to_cartesian(*(inputs[f"elements.{k}"] for k in (
                    "eccentricity", "argument_of_pericenter", "node", "inclination", "mean_anomaly",
                    "semilatus_rectum")), mu)
            elif self.case.initial_form == "ephemeris":  # EPHEM = T: the departure body's state (l. 1402)
                y[IR:IV + 3] = self.body_state(self.case.departure_body, self.case.central_body, inputs["epoch"],
                                               inputs.get("departure.distance", 0.0),
                                               inputs.get("departure.speed", 0.0))
            else:
                for k, ax in enumerate("xyz"):
                    y[IR + k] = inputs[f"initial.{ax}"]
                    y[IV + k] = inputs[f"initial.v{ax}"]
            y[IM] = m0
            y[IC], y[IMD] = self._thrust(1, inputs, m0, y)
        if self.electric is not None and self.electric.spec.launch:
            primer = self._primer0(inputs) if self.costate_stage == 1 else None
            v0 = y[IV:IV + 3].copy()
            y[IV:IV + 3] = electric_vehicle.launch_increment(v0, primer, self.electric.departure_speed(inputs))
            if self.costate_stage == 1 and self.optimum_angle and self.case.dimensions == 3:
                # eq. (68b) fixes lambda_3 with the launched velocity, and eq. (58) launches along
                # the primer that includes it: their common fixed point (a contraction: v_s,d << v)
                for _ in range(50):
                    self._set_costates(y, inputs)
                    before = y[IV:IV + 3].copy()
                    y[IV:IV + 3] = electric_vehicle.launch_increment(v0, y[ILV:ILV + 3].copy(),
                                                                     self.electric.departure_speed(inputs))
                    if np.max(np.abs(y[IV:IV + 3] - before)) <= 1e-13 * np.linalg.norm(before):
                        break
        if self.costate_stage == 1:
            self._set_costates(y, inputs)
        return y

    def body_state(self, body: str, center: str, t_abs: float, distance: float = 0.0,
                   speed: float = 0.0) -> np.ndarray:
        """(R, V) of ``body`` about ``center`` at TDB seconds past J2000 from the case's ephemeris,
        in the case's frame, moved ``distance`` and sped up by ``speed`` along the body's
        velocity about the Sun; the case's dimensions (2: the x-y plane) are kept."""
        s = np.array(self.ephemeris.state(body, center, t_abs), dtype=float)
        if distance or speed:
            helio = self.ephemeris.state(body, "sun" if body != "sun" else "earth", t_abs)
            u = helio[3:] / np.linalg.norm(helio[3:])
            s[:3] += distance * u
            s[3:] += speed * u
        if self.case.dimensions == 2:
            s[2] = s[5] = 0.0
        return s

    def arrival_targets(self, inputs: Mapping[str, float], center: str | None = None,
                        t_final: float | None = None) -> dict[str, float]:
        """EPHEM's arrival targets (l. 1503): the arrival body's x, y, z, vx, vy, vz about
        ``center`` (the case's central body by default) at epoch + the flight time."""
        arr = self.case.level1.arrival if self.case.level1 is not None else None
        if arr is None:
            return {}
        if t_final is None:
            t_final = sum(inputs[f"stage[{s.index}].duration"] for s in self.case.stages)
        s = self.body_state(arr.body, center or self.case.central_body, inputs["epoch"] + t_final,
                            arr.distance, arr.speed)
        values = dict(zip(("x", "y", "z", "vx", "vy", "vz"), map(float, s)))
        return {q: values[q] for q in arr.quantities}

    def seed_costates(self, inputs: dict, vary: Sequence[str]) -> dict:
        """With the alternative set and a level 1 that iterates LAMDA itself (NOPT 1-5), the
        alternative set gives the first trajectory's adjoints (l. 689-690): ``costate.*``
        inputs computed from it at the start of the boundary-value problem."""
        if self.case.costate_form == "direct" or not any(n.startswith("costate.") for n in vary):
            return inputs
        inputs = dict(inputs)
        if self.costate_stage == 1:
            y = self.initial_state(inputs)
        else:  # the state where stage NBVP starts: the first record with a primer
            f = self.fly(inputs)
            lam = np.linalg.norm(f.y[:, ILV:ILV + 3], axis=1)
            y = f.y[int(np.argmax(lam > 0.0))]
        for k, ax in enumerate("xyz"):
            inputs[f"costate.lambda_v.{ax}"] = float(y[ILV + k])
            inputs[f"costate.lambda_r.{ax}"] = float(y[ILR + k])
        inputs["costate.lambda_m"] = float(y[ILM])
        return inputs

    def _complete(self, inputs: Mapping[str, float]) -> Mapping[str, float]:
        """Inputs with what the vehicle model derives from them (the initial mass of eq. (16)
        with the power input)."""
        return self.electric.complete(inputs) if self.electric is not None else inputs

    def _primer0(self, inputs: Mapping[str, float]) -> np.ndarray:
        """Initial primer Lambda_0: LAMDA(1..3), or lambda0 (cos psi0, sin psi0) (74)-(75)."""
        if self._direct_costates(inputs):
            return np.array([inputs[f"costate.lambda_v.{ax}"] for ax in "xyz"])
        lam, psi = inputs["lambda0"], inputs["psi0"]
        return np.array([lam * math.cos(psi), lam * math.sin(psi), 0.0])

    def _direct_costates(self, inputs: Mapping[str, float]) -> bool:
        """LAMDA given, or (alternative set with NOPT 1-5) iterated by level 1 from the first
        trajectory on (l. 690): then ``costate.*`` are among the inputs."""
        return self.case.costate_form == "direct" or "costate.lambda_v.x" in inputs

    def departure(self, inputs: Mapping[str, float], c: float | None = None,
                  md0: float | None = None) -> earth_fixed.Departure:
        """Lift-off and end of the vertical rise of an Earth-fixed start (eqs. (126)-(133))."""
        m0 = inputs["stage[1].mass"]
        if c is None:
            c, md0 = self._thrust(1, inputs, m0)
        d = earth_fixed.departure(inputs, self.environment(inputs), m0, c, md0)
        if self.case.dimensions == 2:  # an equatorial east/west launch: z = 0 up to round-off
            for v in (d.R, d.V, d.R_liftoff, d.V_liftoff):
                v[2] = 0.0
        return d

    def _set_costates(self, y: np.ndarray, inputs: Mapping[str, float]) -> None:
        """Initial adjoints at the start of the first optimal stage (NBVP, l. 1500), in
        place: LAMDA, or the alternative set of eqs. (74)-(79) with this state's R, V, m, c."""
        m0, c = y[IM], y[IC]
        y[ILC] = 0.0  # (lambda_c)_0 = 0, eq. (73)
        if self._direct_costates(inputs):
            for k, ax in enumerate("xyz"):
                y[ILV + k] = inputs[f"costate.lambda_v.{ax}"]
                y[ILR + k] = inputs[f"costate.lambda_r.{ax}"]
            y[ILM] = inputs["costate.lambda_m"]
            if self.optimum_angle and self.case.dimensions == 2:
                # eq. (68a) at departure fixes lambda_5: l1 vy - l2 vx + l4 y - l5 x = 0
                x, yy, vx, vy = y[IR], y[IR + 1], y[IV], y[IV + 1]
                if abs(x) < 1e-9 * math.hypot(x, yy):
                    raise WorkbenchError("eq. (68a) cannot fix lambda_5 with the departure on the y axis")
                y[ILR + 1] = (y[ILV] * vy - y[ILV + 1] * vx + y[ILR] * yy) / x
            elif self.optimum_angle:
                travel_angle_3d(y)
        else:
            # alternative set, eqs. (74)-(79); psi_dot in rad/s
            lam, psi, dpsi, kap = (inputs["lambda0"], inputs["psi0"], inputs["psi_dot0"],
                                   inputs["kappa0"])
            l1, l2 = lam * math.cos(psi), lam * math.sin(psi)
            x, yy, vx, vy = y[IR], y[IR + 1], y[IV], y[IV + 1]
            if self.optimum_angle:
                # eq. (79): kappa_dot0 from the optimum-travel-angle condition
                kdot = (l2 * (vx - yy * dpsi) - l1 * (vy + x * dpsi)) / ((m0 / (c * lam)) * (l2 * x - l1 * yy))
            else:
                kdot = inputs["kappa_dot0"]
            y[ILV], y[ILV + 1] = l1, l2
            y[ILR] = l2 * dpsi - l1 * m0 * kdot / (c * lam)  # (76)
            y[ILR + 1] = -l1 * dpsi - l2 * m0 * kdot / (c * lam)  # (77)
            y[ILM] = c * lam / m0 - kap  # (78)

    def stage_entry(self, i: int, y: np.ndarray, inputs: Mapping[str, float]) -> np.ndarray:
        """State at the start of stage i >= 2: mass set, continuous or decremented (VMASS < 0),
        new c and flow rate; the costates if the boundary-value problem starts here."""
        y = y.copy()
        st = self.case.stages[i - 1]
        if st.mass_input == "set":
            y[IM] = inputs[f"stage[{i}].mass"]
        elif st.mass_input == "drop":
            y[IM] -= inputs[f"stage[{i}].mass_drop"]
        y[IC], y[IMD] = self._thrust(i, inputs, y[IM], y)
        if i == self.costate_stage:
            self._set_costates(y, inputs)
        return y

    # -- flying -----------------------------------------------------------------------
    def fly(self, inputs: Mapping[str, float], sens: Sequence[str] = ()) -> Flight:
        """Integrate one trajectory; ``sens`` lists inputs whose sensitivities are carried."""
        flies = getattr(self.composer.formulation, "fly", None)
        if flies is not None:  # a formulation with its own compiled loop (MAESTRO's averaging)
            return flies(self, self._complete(inputs), tuple(sens))
        case = self.case
        sens = tuple(sens)
        k = len(sens)
        rec = self.records
        rec.reset()
        given = inputs
        inputs = self._complete(inputs)
        y = np.zeros(NY * (1 + k))
        try:
            y[:NY] = self.initial_state(inputs)
        except ValueError as exc:  # e.g. a launch speed below the sphere-of-influence escape
            return _failed(f"departure: {exc}")
        if k:
            S = self._input_sensitivity(lambda inp: self.initial_state(inp), inputs, sens)
            y[NY:] = S.T.reshape(-1)
        t = 0.0
        launch = None
        stage_starts = [0]
        d_prev = np.zeros(2, dtype=np.int64)
        if case.initial_form == "earth-fixed":
            dep = self.departure(inputs, y[IC], y[IMD])
            y_lift = y[:NY].copy()
            y_lift[IR:IR + 3], y_lift[IV:IV + 3], y_lift[IM] = dep.R_liftoff, dep.V_liftoff, inputs["stage[1].mass"]
            write_record(rec.t, rec.y, rec.d, rec.i, rec.h, rec.counters, 0.0, y_lift, d_prev, L.REC_LIFTOFF, -1, 0.0)
            t, launch = dep.t0, dep.site
        stages: list[StageSummary] = []
        params: list[np.ndarray] = []
        centers: list[str] = []
        param_starts: list[int] = []
        shifts: list[tuple[float, str, str]] = []
        center = case.central_body
        bvp_record, sens_start = 0, None
        form = self.composer.formulation
        elemental = not getattr(form, "cartesian", True)
        epoch_column = float(sens.index("epoch")) if "epoch" in sens else -1.0
        mode_switches: list[tuple[float, str]] = []
        if elemental and k:
            raise WorkbenchError(f"model.formulation: {self.case.formulation.name} carries no sensitivity columns "
                                 "(NBODY: non-variational problems only, l. 1019); level 1 uses finite differences")
        ok, message = True, "ok"
        for i, st in enumerate(case.stages, start=1):
            dyn = self.dynamics[i - 1]
            if i > 1:
                y_prev = y[:NY].copy()
                y[:NY] = self.stage_entry(i, y_prev, inputs)
                if k:
                    self._map_stage_entry(i, y, y_prev, inputs, sens)
            p = dyn.pack(self._centred(inputs, center), y[:NY])
            p[dyn.structure.o_core + 1] = epoch_column
            params.append(p)
            centers.append(center)
            param_starts.append(rec.n)
            duration = inputs[f"stage[{i}].duration"]
            t_start = 0.0 if i == 1 else t  # stage 1 includes the vertical rise
            t_end = t_start + duration
            d = dyn.discrete(d_prev)
            dyn.module.initialize(t, y, p, d)
            if elemental:  # e.g. orbit elements where they are well defined (the state stays Cartesian before)
                form.enter(t, y, p, d)
            stage_starts.append(rec.n)
            if i == self.costate_stage:  # where the boundary-value problem starts (NBVP)
                bvp_record = rec.n
                sens_start = y[NY:].reshape(k, NY).T.copy() if k else None
            # all-zero sensitivity columns stay zero (S' = A S, and every jump is linear in S),
            # but for the epoch's, which the planets force
            ks = k if (k and (np.any(y[NY:]) or epoch_column >= 0)) else 0
            ys = y if ks == k else np.ascontiguousarray(y[:NY])
            seg = Segment(dyn, ys, t, t_end, p, d, ks, rec, print_dt=case.output_interval,
                          t_print=_next_print(t, case.output_interval), groups=self._groups(d))
            seg.h = (st.step or duration / 100.0) if getattr(self.integrator, "uses_stage_step", True) else 0.0
            m_start = inputs["stage[1].mass"] if i == 1 else y[IM]
            while True:
                status = self.integrator.integrate(seg)
                t = float(rec.floats[L.F_T])
                tag = dyn.structure.events[int(rec.counters[L.C_EVENT])].tag if status == L.EVENT else ""
                if tag == "formulation-reset":  # a reset that changed the error test's groups: go on
                    seg = Segment(dyn, ys, t, t_end, p, d, ks, rec, print_dt=case.output_interval,
                                  t_print=_next_print(t, case.output_interval), groups=self._groups(d))
                    continue
                if tag == "mode-switch":  # orbit elements <-> rectangular (l. 1024), then on
                    self._switch_mode(ys, p, d)
                    mode_switches.append((t, "elements" if d[L.D_MODE] else "rectangular"))
                    seg = Segment(dyn, ys, t, t_end, p, d, ks, rec, print_dt=case.output_interval,
                                  t_print=_next_print(t, case.output_interval), groups=self._groups(d))
                    continue
                slot = dyn.structure.events[int(rec.counters[L.C_EVENT])] if status == L.EVENT else None
                if tag == "impulse" and slot.decl is not None and slot.decl.jump is not None:
                    # an impulsive burn (a force term's stop): its jump, then on
                    if elemental and d[L.D_MODE]:  # the jump works on R, V
                        self._switch_mode(ys, p, d)
                    slot.decl.jump(t, ys, ks, p, slot.owner.o)
                    if elemental:
                        self._set_mode(ys, p, d)
                    seg = Segment(dyn, ys, t, t_end, p, d, ks, rec, print_dt=case.output_interval,
                                  t_print=_next_print(t, case.output_interval), groups=self._groups(d))
                    continue
                if tag != "origin-shift":
                    break
                if elemental:  # the shift works on R, V
                    form.leave(t, ys, p, d)
                # a sphere-of-influence crossing (l. 981): move the origin, go on to the stage's end
                slot = dyn.structure.events[int(rec.counters[L.C_EVENT])]
                new = self._dominant(slot, center, inputs, t, ys[:NY])
                p = self._origin_shift(dyn, ys, ks, t, p, d, seg.work, inputs, center, new)
                shifts.append((t, center, new))
                center = new
                params.append(p)
                centers.append(center)
                param_starts.append(rec.n)
                if elemental:
                    form.enter(t, ys, p, d)
                seg = Segment(dyn, ys, t, t_end, p, d, ks, rec, print_dt=case.output_interval,
                              t_print=_next_print(t, case.output_interval), groups=self._groups(d))
            if elemental:  # stages meet in rectangular coordinates
                form.leave(t, ys, p, d)
            if ys is not y:
                y[:NY] = ys
            end_flight = False
            if status == L.EVENT:
                slot = dyn.structure.events[int(rec.counters[L.C_EVENT])]
                if slot.user >= 0:
                    end_flight = case.events[slot.user].action == "end-flight"
                elif slot.tag in REGULAR_STOPS:  # a plugin's stop that is an answer, not a fault
                    end_flight = True
                else:
                    ok, message = False, f"stage {i}: {slot.message or slot.name} at t = {t:.6g} s"
            elif status != L.DONE:
                ok, message = False, f"stage {i}: {STATUS_TEXT[status]} at t = {t:.6g} s"
            stages.append(StageSummary(i, t_start, t, m_start, y[IM], y[IC], st.beta))
            if k and f"stage[{i}].duration" in sens and status == L.DONE:
                # a later end of stage i moves its end state along f (and the stages after it)
                f = np.zeros(NY)
                dyn.module.compiled("rhs")(t, np.ascontiguousarray(y[:NY]), p, d, 0, f, seg.work)
                j = sens.index(f"stage[{i}].duration")
                y[NY + j * NY: NY + (j + 1) * NY] += f
            d_prev = d
            if not ok or end_flight:
                break
        n = rec.n
        stage_of = np.zeros(n, dtype=np.int64)
        for s_i, first in enumerate(stage_starts[1:]):
            stage_of[first:] = s_i
        param_of = np.zeros(n, dtype=np.int64)
        for s_i, first in enumerate(param_starts):
            param_of[first:] = s_i
        if elemental:  # records hold the formulation's variables: the flight's records are Cartesian
            mus = np.array([q[L.P_MU] for q in params])[param_of]
            form.records_to_cartesian(rec.t[:n], rec.y[:n], rec.d[:n], mus)
        ints = rec.i[:n].copy()
        kinds, evs = ints[:, L.RI_KIND], ints[:, L.RI_EVENT]
        events, switches = [], 0
        for r in np.flatnonzero(kinds == L.REC_EVENT):
            info = self._event_info[min(int(stage_of[r]), len(self.dynamics) - 1)][int(evs[r])]
            if info[0] >= 0:
                events.append((float(rec.t[r]), case.events[info[0]].quantity))
            switches += info[1]
        S_final = y[NY:].reshape(k, NY).T.copy() if k else None
        k_s = vehicle_mass.structure_factor(inputs, stages, [s.thrust_input for s in case.stages])
        flight = Flight(ok=ok, message=message, t=rec.t[:n].copy(), y=rec.y[:n].copy(), d=rec.d[:n].copy(),
                        kind=kinds, event=evs, step=ints[:, L.RI_STEP], cuts=ints[:, L.RI_CUTS],
                        h=rec.h[:n].copy(), stage_of=stage_of, stages=stages, params=params,
                        dynamics=self._views[:len(params)], sens=S_final, sens_names=sens, switches=switches,
                        steps=int(rec.counters[L.C_STEPS]), cutbacks=int(rec.counters[L.C_CUTS]),
                        rhs_evaluations=int(rec.counters[L.C_FEV]), events=events,
                        tankage_factor=inputs.get("vehicle.tankage_factor", 0.0), structure_factor=k_s,
                        launch=launch, inputs=dict(inputs),
                        liftoff_pressure=self.pressure(0.0) if launch is not None else 0.0,
                        param_of=param_of, centers=centers, shifts=shifts, epoch=inputs.get("epoch"),
                        bvp_record=bvp_record, sens_start=sens_start, mode_switches=mode_switches)
        if rec.counters[L.C_OVERFLOW] and rec.t.shape[0] < MAX_RECORDS:
            # the record did not fit (a long flight of short steps, e.g. a year of a low lunar
            # orbit): fly again with room for it, scaled by the time the full buffer covered
            cap = rec.t.shape[0]
            covered = max(float(rec.t[cap - 1] - rec.t[0]), 1e-300)
            need = int(1.25 * cap * max(float(t - rec.t[0]), covered) / covered) + 1000
            self.records = RecordBuffer(min(MAX_RECORDS, max(need, 2 * cap)), rec.d.shape[1])
            return self.fly(given, sens)
        if rec.counters[L.C_OVERFLOW]:
            # the integrator stops recording when the buffer is full: the last record is not the end
            flight.ok, flight.message = False, (f"more than {rec.t.shape[0]} recorded points: the end of the "
                                                "flight is not recorded (print less often: output.interval, "
                                                "output.steps)")
        if self.electric is not None and stages:
            try:
                flight.arrival_speed = self.electric.arrival_speed(inputs)
                flight.electric = self.electric.summary(inputs, flight)
            except ValueError as exc:  # e.g. a retro speed below the sphere-of-influence escape
                flight.ok, flight.message = False, f"arrival: {exc}"
        return flight

    # -- orbit-element integration (eqs. (109)-(125)) -------------------------------------------
    def _switch_mode(self, y: np.ndarray, p: np.ndarray, d: np.ndarray) -> None:
        """Elements <-> rectangular coordinates at the state y (in place), eqs. (115)-(125)."""
        form = self.composer.formulation
        if d[L.D_MODE]:
            form.from_elements(y, p[L.P_MU])
            d[L.D_MODE] = 0
        else:
            form.to_elements(y, p[L.P_MU])
            d[L.D_MODE] = 1

    def _groups(self, d: np.ndarray):
        """The error test's groups in element mode (the formulation's), else the stage's."""
        form = self.composer.formulation
        hook = getattr(form, "groups_for", None)
        if hook is not None:  # the formulation's own rule (the method table's current row)
            g = hook(d)
            if g is None:
                return None
        elif getattr(form, "cartesian", True) or not d[L.D_MODE] or not hasattr(form, "element_error_groups"):
            return None
        else:  # the orbit elements' element mode
            g = form.element_error_groups
        return np.array([a for a, _ in g], dtype=np.int64), np.array([b for _, b in g], dtype=np.int64)

    # -- end values as functions of the inputs and the two ends of the trajectory ----------------
    def end_values(self, flight: Flight, names: Sequence[str], inputs: Mapping[str, float],
                   y_start: np.ndarray, y_final: np.ndarray) -> np.ndarray:
        """The output quantities ``names`` of ``flight`` with its state at the start of the
        boundary-value problem, its final state and the inputs replaced: what the vehicle
        model (the mass budget, the transversality conditions (70a)-(70d), the capture's
        modified arrival velocity of eq. (62)) makes of a trajectory's two ends. Integrated
        partials chain these cheap maps with the sensitivity columns (a single-stage flight:
        the stage masses are the two ends')."""
        from copy import copy
        from dataclasses import replace

        g = copy(flight)
        g.y = flight.y.copy()
        g.y[flight.bvp_record] = y_start
        g.y[-1] = y_final
        g.inputs = dict(inputs)
        stages = list(flight.stages)
        stages[0] = replace(stages[0], m_start=float(y_start[IM]), c=float(y_start[IC]))
        stages[-1] = replace(stages[-1], m_end=float(y_final[IM]))
        g.stages = stages
        if self.electric is not None:
            g.arrival_speed = self.electric.arrival_speed(inputs)
            g.electric = self.electric.summary(inputs, g)
        return np.array([g.value(n) for n in names])

    def chain_partials(self, flight: Flight, names: Sequence[str]) -> np.ndarray:
        """d(names)/d(x) of a flight with sensitivity columns: the end values' derivatives
        over the final state, the start state and the inputs (central differences of
        :meth:`end_values`, no integration) times the integrated columns."""
        xs = flight.sens_names
        inputs = flight.inputs
        ys, yf = flight.y[flight.bvp_record].copy(), flight.y[-1].copy()
        G = np.zeros((len(names), len(xs)))
        for y, S, which in ((yf, flight.sens, "final"), (ys, flight.sens_start, "start")):
            if S is None:
                continue
            for s in range(NY):
                if not np.any(S[s]):
                    continue
                h = 1e-7 * max(abs(y[s]), _group_norm(y, s), 1e-300)
                yp, ym = y.copy(), y.copy()
                yp[s] += h
                ym[s] -= h
                if which == "final":
                    d = (self.end_values(flight, names, inputs, ys, yp) - self.end_values(flight, names, inputs, ys, ym))
                else:
                    d = (self.end_values(flight, names, inputs, yp, yf) - self.end_values(flight, names, inputs, ym, yf))
                G += np.outer(d / (2 * h), S[s])
        for j, x in enumerate(xs):  # what the inputs do after the flight (v_r, v_l in eqs. (62), (70))
            h = self._step(x, inputs[x])
            up, dn = dict(inputs), dict(inputs)
            up[x] += h
            dn[x] -= h
            G[:, j] += (self.end_values(flight, names, up, ys, yf) - self.end_values(flight, names, dn, ys, yf)) / (2 * h)
        return G

    # -- sphere-of-influence origin shifts (l. 981, fig. 1(b)) --------------------------------
    def _centred(self, inputs: Mapping[str, float], center: str) -> Mapping[str, float]:
        """The inputs a stage packs its parameters from, with the origin an origin shift moved to."""
        from ..ephemerides import NBODY_INDEX

        if center == self.case.central_body:
            return inputs
        return {**inputs, "origin.body": float(NBODY_INDEX[center])}

    def _dominant(self, slot, center: str, inputs, t: float, y: np.ndarray) -> str:
        """The new origin at a crossing: the body entered, or, leaving the central body's
        sphere, the listed body with the smallest sphere of influence that holds the vehicle."""
        from ..constants import BODIES

        bodies = self._shift_bodies()
        entered = bodies[slot.decl.index]
        if entered != center:
            return entered
        t_abs = inputs.get("epoch", 0.0) + t
        inside = [b for b in bodies if b != center and
                  np.linalg.norm(y[IR:IR + 3] - self.body_state(b, center, t_abs)[:3]) < BODIES[b][1]]
        return min(inside, key=lambda b: BODIES[b][1]) if inside else "sun"

    def _shift_bodies(self) -> tuple[str, ...]:
        force = next(f for f in self.composer.forces if f.name == "n-body")
        return force.plugin.body_list(self.case.central_body)

    def _origin_shift(self, dyn, ys, k, t, p_old, d, work, inputs, old: str, new: str) -> np.ndarray:
        """Translate the state from ``old``'s centre to ``new``'s at t (axes kept, costates
        unchanged: the map has the identity as its Jacobian) and return the new parameter
        vector. The sensitivity columns jump as at any state-dependent switch with a
        time-dependent map y+ = y- - E(t) (E the new centre about the old):
        S+ = S- + (f+ - f- - dh/dt) (grad g . S- + dg/dx) / g' + dh/dx,
        g' = grad g . f- + dg/dt, dh/dt = -(V_E, A_E) (the saltation matrix of a translation);
        dg/dx = dg/dt and dh/dx = dh/dt for the epoch's column, zero for the others."""
        t_abs = inputs.get("epoch", 0.0) + t
        E = self.body_state(new, old, t_abs)
        dt = 10.0  # s: the centre's acceleration from its ephemeris velocity
        A = (self.body_state(new, old, t_abs + dt)[3:] - self.body_state(new, old, t_abs - dt)[3:]) / (2 * dt)
        m = dyn.module
        y_minus = np.ascontiguousarray(ys[:NY]).copy()
        p_new = dyn.pack(self._centred(inputs, new), y_minus)
        core = dyn.structure.o_core
        p_new[core:core + 2] = p_old[core:core + 2]  # the stage's mass floor, the epoch's column
        ys[IR:IR + 3] -= E[:3]
        ys[IV:IV + 3] -= E[3:]
        if k:
            rhs = m.compiled("rhs")
            f_minus, f_plus = np.zeros(NY), np.zeros(NY)
            rhs(t, y_minus, p_old, d, 0, f_minus, work)
            rhs(t, np.ascontiguousarray(ys[:NY]), p_new, d, 0, f_plus, work)
            j = int(self.records.counters[L.C_EVENT])
            g_y, g_t = self._event_gradient(m, j, t, y_minus, p_old, d, work)
            gdot = float(g_y @ f_minus) + g_t
            h_t = np.zeros(NY)
            h_t[IR:IR + 3], h_t[IV:IV + 3] = -E[3:], -A
            S = ys[NY:NY * (1 + k)].reshape(k, NY)
            jump = f_plus - f_minus - h_t
            je = int(p_old[core + 1])
            for col in range(k):
                # the epoch moves the planets under the event and the map: g and h depend on
                # epoch + t, so d/d epoch adds g_t to the crossing and h_t to the state
                direct = g_t if col == je else 0.0
                S[col] += jump * ((float(g_y @ S[col]) + direct) / gdot)
                if col == je:
                    S[col] += h_t
        return p_new

    @staticmethod
    def _event_gradient(m, j, t, y, p, d, work):
        """dg/dy and dg/dt of event j by central differences of the compiled event function."""
        g_y = np.zeros(NY)
        for s in range(NY):
            h = 1e-7 * max(abs(y[s]), _group_norm(y, s), 1e-12)
            yp, ym = y.copy(), y.copy()
            yp[s] += h
            ym[s] -= h
            g_y[s] = (m.event(j, t, yp, p, d, work) - m.event(j, t, ym, p, d, work)) / (2 * h)
        h = 1.0
        g_t = (m.event(j, t + h, y, p, d, work) - m.event(j, t - h, y, p, d, work)) / (2 * h)
        return g_y, g_t

    # -- sensitivities of the cheap maps (initial state, stage entry) ---------------------
    @staticmethod
    def _step(name: str, value: float) -> float:
        return 1e-6 * max(abs(value), Q.get(name).scale * 1e-3)

    def _input_sensitivity(self, fn, inputs, sens) -> np.ndarray:
        """d fn(inputs) / d x_j by central differences (fn is cheap: no integration)."""
        S = np.zeros((NY, len(sens)))
        work = dict(inputs)
        for j, name in enumerate(sens):
            if name.endswith(".duration"):
                continue  # enters at the end of its stage
            x0 = work[name]
            h = self._step(name, x0)
            work[name] = x0 + h
            fp = fn(work)
            work[name] = x0 - h
            fm = fn(work)
            work[name] = x0
            S[:, j] = (fp - fm) / (2 * h)
        return S

    def _map_stage_entry(self, i, y, y_prev, inputs, sens):
        """Carry the sensitivity columns through the stage-entry map of stage i."""
        k = len(sens)
        S = y[NY:].reshape(k, NY).T
        J = np.eye(NY)
        # the costates set at this stage depend on its entry state (eqs. (74)-(79))
        slots = range(NY) if i == self.costate_stage else (IM, IC, IMD)
        for s in slots:
            h = 1e-7 * max(abs(y_prev[s]), 1e-12)
            yp, ym = y_prev.copy(), y_prev.copy()
            yp[s] += h
            ym[s] -= h
            J[:, s] = (self.stage_entry(i, yp, inputs) - self.stage_entry(i, ym, inputs)) / (2 * h)
        S_new = J @ S + self._input_sensitivity(lambda inp: self.stage_entry(i, y_prev, inp), inputs, sens)
        y[NY:] = S_new.T.reshape(-1)
