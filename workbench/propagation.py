"""MAESTRO's propagation methods on any case's force model: Encke with rectification and
averaged mean elements with the osculating-to-mean start-up (CR-132910 l. 3276-3418,
1802-1995). Cowell is the engine's own flight (:class:`workbench.engine.flight.FlightModel`).

The methods use the case's generated Cowell right-hand side for the total acceleration
(stage 1's force terms, with their parameter blocks packed as for a flight) and the
compiled loops of :mod:`workbench.kernels.propagators`. Limits: one coasting stage; the
discrete states of the terms (a shadow flag, a drag segment) keep the values they have at
the start (the engine's event machinery serves Cowell flights).

::

    from workbench import propagation
    run = propagation.encke(case)                     # total states at every step
    mean = propagation.averaged(case, nord=6, intervals=3)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .kernels import elements as EL
from .kernels import propagators as K
from .kernels.layout import NY, P_MU


@dataclass
class Propagation:
    method: str
    t: np.ndarray  # s from departure
    states: np.ndarray  # (n, 6): Cartesian (m, m/s), or mean elements (e, omega, Omega, i, M, p)
    steps: int
    rectifications: int = 0

    @property
    def final(self) -> np.ndarray:
        return self.states[-1]


class CaseDynamics:
    """Stage 1's compiled right-hand side of a case with its parameters at the start
    (``model``, ``inputs``: those of a :class:`~workbench.engine.flight.FlightModel` already
    built, e.g. by a formulation that flies itself; else the case's own)."""

    def __init__(self, case, registry=None, model=None, inputs=None):
        from .engine.flight import FlightModel

        self.case = case
        self.inputs = dict(case.inputs if inputs is None else inputs)
        if model is None:
            if case.formulation.name != "cowell":  # the loops take the total acceleration from Cowell's right-hand side
                from dataclasses import replace

                from .case.model import PluginUse

                case = replace(case, formulation=PluginUse("cowell"))
            from .dynamics.compose import Composer
            from .registry import default_registry

            sd = Composer(case, registry or default_registry()).stage(case.stages[0])
            self.y0 = FlightModel(case).initial_state(self.inputs)[:NY].copy()
        else:
            sd = model.dynamics[0]
            self.y0 = model.initial_state(self.inputs)[:NY].copy()
        self.stage = sd
        self.p = sd.pack(self.inputs, self.y0)
        self.d = sd.discrete(np.zeros(2, dtype=np.int64))
        sd.module.initialize(0.0, self.y0, self.p, self.d)
        self.rhs = sd.module.compiled("rhs")
        self.mu = float(self.p[P_MU])
        self.duration = float(self.inputs["stage[1].duration"])


def _run(method, dyn, s0, ctx, t0, t_end, rtol, atol, rect, max_steps=200000, h0=0.0, h_max=math.inf):
    out_t = np.zeros(max_steps + 1)
    out_s = np.zeros((max_steps + 1, 6))
    n, steps, rects, status = K.integrate(method, dyn.rhs, t0, np.ascontiguousarray(s0, dtype=float), t_end,
                                          dyn.p, dyn.d, ctx, dyn.y0, rtol, atol, h0, h_max, max_steps, rect,
                                          out_t, out_s)
    if status:
        raise RuntimeError(f"propagation: more than {max_steps} steps before t = {t_end} s")
    return out_t[:n].copy(), out_s[:n].copy(), steps, rects


def _period(dyn) -> float:
    e, om, node, inc, M, p = EL.from_cartesian(*map(float, dyn.y0[:6]), dyn.mu)
    return 2.0 * math.pi * math.sqrt((p / (1.0 - e * e)) ** 3 / dyn.mu) if e < 1.0 else math.inf


def encke(case, t_end: float | None = None, rtol: float = 1e-12, atol: float = 1e-9, rect: float = 1e-3,
          steps_per_revolution: float = 16.0, dyn: CaseDynamics | None = None) -> Propagation:
    """Encke's method with rectification (METH 2) from the case's initial state; at least
    ``steps_per_revolution`` steps per period of the initial conic."""
    dyn = dyn or CaseDynamics(case)
    ctx = np.zeros(10)
    ctx[1:7] = dyn.y0[:6]
    t, s, steps, rects = _run(K.ENCKE, dyn, np.zeros(6), ctx, 0.0, dyn.duration if t_end is None else t_end,
                              rtol, atol, rect, h_max=_period(dyn) / steps_per_revolution)
    return Propagation("encke", t, s, steps, rects)


def cowell(case, t_end: float | None = None, rtol: float = 1e-12, atol: float = 1e-9,
           dyn: CaseDynamics | None = None, t0: float = 0.0, state0: np.ndarray | None = None) -> Propagation:
    """Cowell (METH 1) on the same loop as the other methods (the engine's flight is the
    reference Cowell; this one serves the method table's segments)."""
    dyn = dyn or CaseDynamics(case)
    s0 = dyn.y0[:6] if state0 is None else state0
    t, s, steps, _ = _run(K.COWELL, dyn, s0, np.zeros(10), t0, dyn.duration if t_end is None else t_end,
                          rtol, atol, 0.0, h_max=_period(dyn) / 16.0)
    return Propagation("cowell", t, s, steps)


def elements(case, t_end: float | None = None, rtol: float = 1e-12, atol: float = 1e-14,
             dyn: CaseDynamics | None = None) -> Propagation:
    """The element equations of METH 7 (p, e cos omega, e sin omega, u, i, Omega; regular
    at e = 0, not at i = 0). Records are Cartesian."""
    dyn = dyn or CaseDynamics(case)
    s0 = np.array(K.u_set_from_cartesian(dyn.mu, *map(float, dyn.y0[:6])))
    t, s, steps, _ = _run(K.ELEMENTS_U, dyn, s0, np.zeros(10), 0.0, dyn.duration if t_end is None else t_end,
                          rtol, atol, 0.0, h_max=_period(dyn) / 16.0)
    return Propagation("elements", t, s, steps)


METHODS = ("cowell", "encke")


def switched(case, table, rtol: float = 1e-12, atol: float = 1e-9, dyn: CaseDynamics | None = None) -> Propagation:
    """MAESTRO's method table (TMETH/KMETH, l. 995-999): ``table`` is a list of
    (end time s, method) with the methods of :data:`METHODS`; each segment starts from the
    previous one's end state (Encke rectified to it: xi = 0 on the new reference), so the
    Cartesian state is continuous at every switch."""
    dyn = dyn or CaseDynamics(case)
    t0, state = 0.0, dyn.y0[:6].copy()
    ts, ss, steps, rects = [], [], 0, 0
    h_max = _period(dyn) / 16.0
    for t_end, method in table:
        if method not in METHODS:
            raise ValueError(f"method table: unknown method {method!r} (valid: {', '.join(METHODS)})")
        if not t_end > t0:
            raise ValueError(f"method table: times must increase ({t_end} after {t0})")
        ctx = np.zeros(10)
        if method == "encke":
            ctx[0], ctx[1:7] = t0, state
            s0 = np.zeros(6)
        else:
            s0 = state
        code = K.ENCKE if method == "encke" else K.COWELL
        t, s, n, r = _run(code, dyn, s0, ctx, t0, t_end, rtol, atol, 1e-3, h_max=h_max)
        ts.append(t if not ts else t[1:])
        ss.append(s if not ss else s[1:])
        steps, rects = steps + n, rects + r
        t0, state = t[-1], s[-1].copy()
    return Propagation("switched", np.concatenate(ts), np.concatenate(ss), steps, rects)


def quadrature(nord: int, intervals: int) -> np.ndarray:
    """The averaging's context: [.., nord, intervals, nodes, weights] (Gauss-Legendre on
    [-1, 1], generated numerically: the printed table has 11 misprints, inventory 7.9)."""
    if not (2 <= nord <= 16 and 1 <= intervals <= 16):
        raise ValueError(f"averaging: nord must be 2..16 (NORD) and intervals 1..16 (INT); got {nord}, {intervals}")
    x, w = np.polynomial.legendre.leggauss(nord)
    return np.concatenate([np.zeros(8), [nord, intervals], x, w])


def averaged(case, t_end: float | None = None, nord: int = 6, intervals: int = 3, rtol: float = 1e-11,
             atol: float = 1e-14, mean0: np.ndarray | None = None, t0: float = 0.0,
             dyn: CaseDynamics | None = None) -> Propagation:
    """The averaged equations (METH 5) from mean elements ``mean0`` at ``t0`` (default the
    start-up of :func:`mean_start`)."""
    dyn = dyn or CaseDynamics(case)
    if mean0 is None:
        t0, mean0 = mean_start(case, dyn=dyn)
    t, s, steps, _ = _run(K.AVERAGED, dyn, mean0, quadrature(nord, intervals), t0,
                          dyn.duration if t_end is None else t_end, rtol, atol, 0.0, h0=3600.0)
    return Propagation("averaged", t, s, steps)


def osculating(states: np.ndarray, mu: float) -> np.ndarray:
    """(n, 6) osculating elements (e, omega, Omega, i, M, p) of Cartesian states."""
    return np.array([EL.from_cartesian(*map(float, s[:6]), mu) for s in states])


def running_mean(t: np.ndarray, elements: np.ndarray, t_mid: float, span: float) -> np.ndarray:
    """The time average of the elements over [t_mid - span/2, t_mid + span/2] (trapezoids
    on the records; the angles unwrapped; M less the mean motion's drift, so its mean is
    the one at t_mid)."""
    sel = (t >= t_mid - 0.5 * span - 1e-9) & (t <= t_mid + 0.5 * span + 1e-9)
    tt, el = t[sel], elements[sel].copy()
    for j in (1, 2, 3, 4):
        el[:, j] = np.unwrap(el[:, j])
    n = np.polyfit(tt - t_mid, el[:, 4], 1)[0]
    el[:, 4] -= n * (tt - t_mid)
    return np.trapezoid(el, tt, axis=0) / (tt[-1] - tt[0])


def mean_start(case, dyn: CaseDynamics | None = None, points: int = 400,
               arc: list | None = None) -> tuple[float, np.ndarray]:
    """MAESTRO's AVSTRT (l. 1974-1995): integrate the osculating motion for one revolution
    (Encke here, at rtol 1e-12) and take the time average of the elements; the mean
    elements hold at half the period. Returns (t, mean elements); ``arc``, if given,
    receives the osculating start-up's (t, Cartesian states, steps)."""
    dyn = dyn or CaseDynamics(case)
    period = _period(dyn)
    ctx = np.zeros(10)
    ctx[1:7] = dyn.y0[:6]
    t, s, n, _ = _run(K.ENCKE, dyn, np.zeros(6), ctx, 0.0, period, 1e-12, 1e-9, 1e-3, h_max=period / 16.0)
    if arc is not None:
        arc.extend((t, s, n))
    # resample on a uniform grid by the conic through the nearest record (short arcs)
    from .astro import kepler

    grid = np.linspace(0.0, period, points + 1)
    states = np.empty((grid.size, 6))
    for k, tk in enumerate(grid):
        i = int(np.clip(np.searchsorted(t, tk), 1, len(t) - 1))
        i = i if abs(t[i] - tk) < abs(t[i - 1] - tk) else i - 1
        r, v = kepler(dyn.mu, s[i, :3], s[i, 3:], tk - t[i])
        states[k, :3], states[k, 3:] = r, v
    return 0.5 * period, running_mean(grid, osculating(states, dyn.mu), 0.5 * period, period)


def mean_states(run: Propagation, mu: float) -> np.ndarray:
    """(n, 6) Cartesian states of an averaged run's mean elements (the mean conic's)."""
    return np.array([EL.to_cartesian(*map(float, e), mu) for e in run.states])


def as_flight(model, inputs, t: np.ndarray, states: np.ndarray, steps: int, message: str = "ok",
              evaluations: int = 0):
    """A one-stage coasting :class:`~workbench.engine.flight.Flight` from a library loop's
    Cartesian records (t from departure, s; (n, 6) states), with the stage's parameters, so
    that quantities, reports and the JSON result read it like an engine flight."""
    from .engine.flight import Flight, StageSummary
    from .kernels import layout as L

    dyn = model.dynamics[0]
    n = len(t)
    y0 = model.initial_state(inputs)[:NY]
    y = np.tile(y0, (n, 1))
    y[:, :6] = states
    p = dyn.pack(inputs, y0)
    d = np.tile(dyn.discrete(np.zeros(2, dtype=np.int64)), (n, 1))
    kind = np.full(n, L.REC_STEP, dtype=np.int64)
    kind[0], kind[-1] = L.REC_START, L.REC_END
    z = np.zeros(n, dtype=np.int64)
    h = np.concatenate([[0.0], np.diff(t)])
    m = float(y0[L.IM])
    stage = StageSummary(1, 0.0, float(t[-1]), m, m, float(y0[L.IC]), model.case.stages[0].beta)
    return Flight(ok=True, message=message, t=np.asarray(t, dtype=float), y=y, d=d, kind=kind, event=z - 1,
                  step=np.arange(n, dtype=np.int64), cuts=z, h=h, stage_of=z, stages=[stage], params=[p],
                  dynamics=model._views[:1], sens=None, sens_names=(), switches=0, steps=int(steps), cutbacks=0,
                  rhs_evaluations=int(evaluations), inputs=dict(inputs), param_of=z.copy(),
                  centers=[model.case.central_body], epoch=inputs.get("epoch"))
