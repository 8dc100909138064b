"""Flying a case: initial state from the inputs, stages, events, sensitivities.

:class:`FlightModel` is built once from a case; :meth:`FlightModel.fly` integrates one
trajectory for a set of input values (quantity name -> SI value), optionally with the
sensitivity columns d y / d x_j of chosen inputs (NBODY's integrated partials). The
integration itself runs in the integrator plugin (compiled for ``nbody-rk4``); Python
is re-entered at stage ends and user events only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from .. import quantities as Q
from ..case.model import Case
from ..constants import G0
from ..errors import WorkbenchError
from ..kernels import rk4_nbody as K
from ..kernels import trajectory_quantities as TQ
from ..kernels.dynamics import rhs
from ..kernels.layout import (
    IC, ILM, ILR, ILV, IM, IMD, IR, IV, NP, NY, P_ALPHA, P_ALPHAC, P_BETA, P_COAST, P_MU, P_RBODY,
    P_SOLAR, P_STEER, P_TSKIP0, P_TSKIP1, STEER_NONE, STEER_OPTIMAL, STEER_SPECIFIED,
)
from ..registry import Registry, default_registry
from .segment import EventArrays, RecordBuffer, Segment

STATUS_TEXT = {K.DONE: "ok", K.EVENT: "event", K.MAX_STEPS: "step limit reached",
               K.FAILED: "integration failed (non-finite state or vanishing step)"}


@dataclass
class StageSummary:
    index: int
    t_start: float
    t_end: float
    m_start: float
    m_end: float
    c: float

    @property
    def delta_v(self) -> float:
        """Ideal velocity increment c ln(m_start/m_end) (the printed DELV)."""
        return self.c * math.log(self.m_start / self.m_end) if self.m_end > 0 else math.inf

    @property
    def mass_ratio(self) -> float:
        return self.m_end / self.m_start


@dataclass
class Flight:
    """One integrated trajectory."""

    ok: bool
    message: str
    t: np.ndarray  # record times, s
    y: np.ndarray  # record states (n, NY)
    info: np.ndarray  # eps, kind, theta, step, cutbacks
    stages: list[StageSummary]
    params: list[np.ndarray]  # parameter vector per stage
    sens: np.ndarray | None  # (NY, k) d y_final / d x at the end of the flight
    sens_names: tuple[str, ...]
    switches: int
    steps: int
    cutbacks: int
    rhs_evaluations: int
    events: list[tuple[float, str]] = field(default_factory=list)

    @property
    def final_t(self) -> float:
        return float(self.t[-1])

    @property
    def final_y(self) -> np.ndarray:
        return self.y[-1]

    @property
    def final_theta(self) -> float:
        return float(self.info[-1, 2])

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
        return self.final_mass / self.initial_mass

    def value(self, name: str) -> float:
        """An output quantity at the end of the flight (SI)."""
        q = Q.get(name)
        if q.kind == "vehicle":
            return float(q.evaluate(self))
        if q.kind != "state":
            raise KeyError(f"{name} is not an output quantity")
        return float(TQ.evaluate(q.code, self.final_t, self.final_y, self.params[-1], self.final_theta))

    def gradient(self, name: str) -> np.ndarray | None:
        """d(quantity)/d(final state) by central differences of the compiled quantity,
        or None for quantities that are not functions of the final state alone."""
        q = Q.get(name)
        if q.kind != "state" or q.code == TQ.Q_TIME:
            return None
        y = self.final_y.copy()
        p, th, t = self.params[-1], self.final_theta, self.final_t
        g = np.zeros(NY)
        for i in range(NY):
            h = 1e-7 * max(abs(y[i]), _group_norm(y, i), 1e-300)
            if h == 0.0:
                continue
            y0 = y[i]
            y[i] = y0 + h
            fp = TQ.evaluate(q.code, t, y, p, th)
            y[i] = y0 - h
            fm = TQ.evaluate(q.code, t, y, p, th)
            y[i] = y0
            g[i] = (fp - fm) / (2 * h)
        return g


def _group_norm(y, i):
    if i in (IM, ILM, IC, IMD):
        return abs(y[i])
    g = (i // 3) * 3 if i < 6 else (ILV if i < ILR else ILR)
    return float(np.sqrt(y[g] ** 2 + y[g + 1] ** 2 + y[g + 2] ** 2))


class FlightModel:
    """A case made ready to fly: plugins instantiated, parameter vectors built."""

    def __init__(self, case: Case, registry: Registry | None = None, optimum_angle: bool = False):
        registry = registry or default_registry()
        self.case = case
        self.optimum_angle = optimum_angle  # NOPT 3, 5, 7: eq. (68a)/(79) at departure
        self.base = np.zeros(NP)
        self.base[P_TSKIP0] = self.base[P_TSKIP1] = -1.0
        for use in case.forces:
            plugin = registry.get("forces", use.name)(**use.options)
            plugin.configure(self.base)
        integ_cls = registry.get("integrators", case.integrator.name)
        self.integrator = integ_cls(**case.integrator.options)
        self.records = RecordBuffer()
        self.events = self._event_arrays()

    # -- inputs -> compiled data ------------------------------------------------------
    def _event_arrays(self) -> EventArrays:
        evs = self.case.events
        if not evs:
            return EventArrays.empty()
        return EventArrays(
            codes=np.array([Q.get(e.quantity).code for e in evs], dtype=np.int64),
            targets=np.array([e.target for e in evs], dtype=float),
            arm_codes=np.array([Q.get(e.armed_quantity).code if e.armed_quantity else TQ.Q_TIME
                                for e in evs], dtype=np.int64),
            arm_values=np.array([e.armed_above if e.armed_quantity else 0.0 for e in evs]),
            active=np.ones(len(evs), dtype=np.int64))

    def stage_params(self, i: int) -> np.ndarray:
        st = self.case.stages[i - 1]
        p = self.base.copy()
        p[P_STEER] = {"optimal": STEER_OPTIMAL, "specified": STEER_SPECIFIED, "none": STEER_NONE}[st.steering]
        p[P_COAST] = 1.0 if st.coast else 0.0
        p[P_ALPHA], p[P_BETA] = st.alpha, st.beta
        p[P_ALPHAC] = 1.0 if st.alpha_reference == "circumferential" else 0.0
        p[P_SOLAR] = 0.0
        return p

    def _thrust(self, i: int, inputs: Mapping[str, float], m_start: float) -> tuple[float, float]:
        """Exhaust speed c and flow rate mdot0 (< 0) of stage i, eqs. (6)."""
        st = self.case.stages[i - 1]
        c = inputs[f"stage[{i}].isp"] * G0
        if st.thrust_input == "flow_rate":
            md0 = -inputs[f"stage[{i}].flow_rate"]
        elif st.thrust_input == "thrust_to_weight":
            md0 = -inputs[f"stage[{i}].thrust_to_weight"] * m_start * G0 / c  # eq. (6)
        else:
            md0 = 0.0
        return c, md0

    def initial_state(self, inputs: Mapping[str, float]) -> np.ndarray:
        """The 16-slot state at departure from input values (SI)."""
        y = np.zeros(NY)
        for k, ax in enumerate("xyz"):
            y[IR + k] = inputs[f"initial.{ax}"]
            y[IV + k] = inputs[f"initial.v{ax}"]
        m0 = inputs["stage[1].mass"]
        y[IM] = m0
        y[IC], y[IMD] = self._thrust(1, inputs, m0)
        c = y[IC]
        if self.case.costate_form == "direct":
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
        return y

    def stage_entry(self, i: int, y: np.ndarray, inputs: Mapping[str, float]) -> np.ndarray:
        """State at the start of stage i >= 2: mass set or continuous, new c and flow rate."""
        y = y.copy()
        st = self.case.stages[i - 1]
        if st.mass_input == "set":
            y[IM] = inputs[f"stage[{i}].mass"]
        y[IC], y[IMD] = self._thrust(i, inputs, y[IM])
        return y

    # -- flying -----------------------------------------------------------------------
    def fly(self, inputs: Mapping[str, float], sens: Sequence[str] = ()) -> Flight:
        """Integrate one trajectory; ``sens`` lists inputs whose sensitivities are carried."""
        case = self.case
        sens = tuple(sens)
        k = len(sens)
        rec = self.records
        rec.reset()
        y = np.zeros(NY * (1 + k))
        y[:NY] = self.initial_state(inputs)
        if k:
            S = self._input_sensitivity(lambda inp: self.initial_state(inp), inputs, sens)
            y[NY:] = S.T.reshape(-1)
        ev = self.events
        ev.active[:] = 1
        t = 0.0
        stages: list[StageSummary] = []
        params: list[np.ndarray] = []
        events: list[tuple[float, str]] = []
        ok, message = True, "ok"
        n_st = len(case.stages)
        i = 1
        while i <= n_st:
            st = case.stages[i - 1]
            if i > 1:
                y_prev = y[:NY].copy()
                y[:NY] = self.stage_entry(i, y_prev, inputs)
                if k:
                    self._map_stage_entry(i, y, y_prev, inputs, sens)
            p = self.stage_params(i)
            params.append(p)
            duration = inputs[f"stage[{i}].duration"]
            t_end = t + duration
            eps = K.engine_state(y[:NY], p, 1.0)
            seg = Segment(y=y, t=t, t_end=t_end, p=p, eps=eps, k=k, events=ev, records=rec,
                          print_dt=case.output_interval, t_print=t + case.output_interval)
            seg.h = st.step or duration / 100.0  # STEP default t_f/100 (l. 954)
            m_start = y[IM]
            end_flight = False
            while True:
                status = self.integrator.integrate(seg)
                if status == K.EVENT:
                    j = int(rec.counters[K.C_EVENT])
                    e = case.events[j]
                    events.append((seg.t, e.quantity))
                    if e.once:
                        ev.active[j] = 0
                    if e.action == "continue":
                        continue
                    if k:
                        f = np.zeros(NY * (1 + k))
                        rhs(seg.t, y, p, seg.eps, 0, f)
                        K.free_time_correction(j, seg.t, y, p, seg.theta, ev.codes, ev.targets, k, f[:NY])
                    end_flight = e.action == "end-flight"
                    break
                if status != K.DONE:
                    ok, message = False, f"stage {i}: {STATUS_TEXT[status]} at t = {seg.t:.6g} s"
                break
            t = seg.t
            stages.append(StageSummary(i, t_end - duration, t, m_start, y[IM], y[IC]))
            if k and f"stage[{i}].duration" in sens and status == K.DONE:
                # a later end of stage i moves its end state along f (and the stages after it)
                f = np.zeros(NY)
                rhs(t, y[:NY], p, seg.eps, 0, f)
                j = sens.index(f"stage[{i}].duration")
                y[NY + j * NY: NY + (j + 1) * NY] += f
            if not ok or end_flight:
                break
            i += 1
        n = int(rec.counters[K.C_NREC])
        S_final = y[NY:].reshape(k, NY).T.copy() if k else None
        return Flight(ok=ok, message=message, t=rec.t[:n].copy(), y=rec.y[:n].copy(),
                      info=rec.info[:n].copy(), stages=stages, params=params, sens=S_final,
                      sens_names=sens, switches=int(rec.counters[K.C_SWITCHES]),
                      steps=int(rec.counters[K.C_STEPS]), cutbacks=int(rec.counters[K.C_CUTS]),
                      rhs_evaluations=int(rec.counters[K.C_FEV]), events=events)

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
        for s in (IM, IC, IMD):
            h = 1e-7 * max(abs(y_prev[s]), 1e-12)
            yp, ym = y_prev.copy(), y_prev.copy()
            yp[s] += h
            ym[s] -= h
            J[:, s] = (self.stage_entry(i, yp, inputs) - self.stage_entry(i, ym, inputs)) / (2 * h)
        S_new = J @ S + self._input_sensitivity(lambda inp: self.stage_entry(i, y_prev, inp), inputs, sens)
        y[NY:] = S_new.T.reshape(-1)
