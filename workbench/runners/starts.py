"""Normalized costate starts for ``costates: auto``: where the random starts are drawn, and
the problems they are solved on.

The costates of a fuel-optimal problem are fixed only up to a positive factor: every
multiple of an extremal's adjoint vector flies the same trajectory (the adjoint equations
(46) are linear in it; the steering (48) and the switching (47) see only its direction and
sign). NBODY fixes the factor by holding one costate (lambda_m, or lambda_1 without coast
arcs), which leaves the user to guess a value of the right size and sign. Here:

* the starts are drawn on the unit sphere of the direct costates (Lambda, Lambda_r,
  lambda_m) in the case's canonical units (:mod:`workbench.engine.canonical`: M/V, M/L and
  1), where each component has the size the solutions have, with the primer's rate at
  departure tied to the orbit's (:meth:`CostateStarts.draw`): Lambda, Lambda_r and lambda_m
  point every way, and |Lambda_r| = w |Lambda| with w from 1/3 to 3 orbit rates;
* with coast arcs all the direct costates are unknowns and the factor is fixed by one more
  end condition, ``costate_norm`` = 1: the *normalized problem*
  (:meth:`CostateStarts.normalized_case`), whose solution flies the case's own trajectory.
  The smoothed problems of the homotopy (:mod:`.homotopy`) add their cost multiplier nu0 to
  the unknowns and to the norm, with the condition lambda_m(t_f) = nu0 (Jiang, Baoyin and
  Li's normalization), or hold nu0 = 1;
* without coast arcs lambda_m does not act on the trajectory, and the case's own problem
  (its parameterization: LAMDA with the thrust for lambda_1, or the alternative set with
  lambda0 = |Lambda| = 1) is solved from each start.

A start is converted to the case's own costate inputs at the departure state
(:meth:`CostateStarts.case_inputs`): the direct set as it is, or the alternative set of
eqs. (74)-(78) inverted (psi0 = atan2(lambda_2, lambda_1), psi_dot0 and kappa_dot0 from
(76)-(77), kappa0 from (78)), scaled to lambda0 = 1.
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import MappingProxyType

import numpy as np

from ..case.electric import optimize_pair
from ..case.model import Case, CostatesSpec, MatchSpec, PluginUse
from ..kernels.layout import IC, ILM, ILR, ILV, IM
from ..engine.canonical import CanonicalUnits, costate_norm
from .scaling import ALTERNATIVE_COSTATES, DIRECT_COSTATES, is_costate

#: the normalization: the adjoint vector at departure on the unit sphere (canonical units)
GAUGE_MATCH = MatchSpec("costate_norm", 1.0, 1.0)
#: the smoothed problems' cost multiplier nu0 and their condition lambda_m(t_f) = nu0
MULTIPLIER = "smoothing.multiplier"
EXCESS_MATCH = MatchSpec("smoothing.mass_costate_excess", 0.0, 1.0)
#: the band of the primer's rate at departure the starts are drawn in (``level1.start.draw``
#: orbit-rate): |Lambda_r| / |Lambda| log-uniform within a factor of 3 of the orbit's rate
ORBIT_RATE_BAND = (1.0 / 3.0, 3.0)
ALTERNATIVE_DEFAULTS = {"psi0": 0.0, "psi_dot0": 0.0, "kappa0": 0.0, "kappa_dot0": 0.0, "lambda0": 1.0}


#: end conditions on the adjoint, not on the flight's state: the flyby conditions (69), the
#: primer, the switching function and their rates
ADJOINT_CONDITIONS = ("kappa", "kappa_dot", "lambda", "lambda_m", "psi", "psi_dot")
ADJOINT_PREFIXES = ("primer_over_lambda_m.", "lambda_v.", "lambda_r.")


def is_adjoint_condition(name: str) -> bool:
    return name in ADJOINT_CONDITIONS or name.startswith(ADJOINT_PREFIXES)


def _direct_names(dims: int, optimum_angle: bool) -> list[str]:
    """The free direct costates: (Lambda, Lambda_r, lambda_m) of the case's dimensions,
    without those the optimum travel angle fixes (eq. (68a) lambda_5 in 2-D, eq. (68b)
    lambda_3, lambda_5, lambda_6 in 3-D)."""
    axes = "xy" if dims == 2 else "xyz"
    names = [f"costate.lambda_v.{a}" for a in axes] + [f"costate.lambda_r.{a}" for a in axes] + ["costate.lambda_m"]
    if optimum_angle:
        fixed = {"costate.lambda_r.y"} if dims == 2 else {"costate.lambda_v.z", "costate.lambda_r.y",
                                                          "costate.lambda_r.z"}
        names = [n for n in names if n not in fixed]
    return names


class CostateStarts:
    """The starts and problems of a case with ``costates: auto`` (``case.level1.start``)."""

    def __init__(self, case: Case, model):
        self.case = case
        l1 = case.level1
        self.spec = l1.start
        self.coast = any(st.steering == "optimal" and st.coast for st in case.stages)
        self.direct = _direct_names(case.dimensions, l1.preset in (3, 5, 7))
        # level1.optimize's pairs (an optimum vehicle parameter and its transversality
        # condition, eqs. (70a)-(70d)) are held at the case's first guesses while the starts
        # are solved: the costates first, the vehicle with them in the case's own problem
        pairs = [optimize_pair(k, case.stages[0].thrust_input) for k in l1.optimize]
        held = {u for u, _ in pairs} | {c for _, c in pairs}
        self.physical = [n for n in l1.vary if not is_costate(n) and n not in held]
        self.match = tuple(m for m in l1.match if m.quantity not in held)
        self.units = CanonicalUnits.of(model, dict(case.inputs))

    @property
    def normalized(self) -> bool:
        """Solved as the normalized problem (coast arcs) rather than the case's own."""
        return self.coast

    # -- drawing ----------------------------------------------------------------------------
    @property
    def orbit_rate(self) -> bool:
        """``level1.start.draw: orbit-rate``: the starts drawn around the orbit's rate, and a
        start that fails in every try tried at it (:meth:`draw`, :meth:`at_orbit_rate`)."""
        return self.spec.draw == "orbit-rate"

    def draw(self, rng: np.random.Generator, n: int, multiplier: bool = False,
             orbit_rate: bool | None = None) -> np.ndarray:
        """``n`` unit directions of the free direct costates (canonical units): Gaussian
        vectors (every direction of Lambda, of Lambda_r and of the whole equally likely) with
        the block of Lambda_r rescaled to |Lambda_r| = w |Lambda|, w log-uniform in
        :data:`ORBIT_RATE_BAND` (1/3 to 3 times n = 1, the circular orbit rate at the
        departure radius), then normalized; with ``multiplier`` the sphere of (costates,
        nu0) with nu0 >= 0, the smoothed problems' cost multiplier last. ``orbit_rate``
        (default: the case's ``draw``, :attr:`orbit_rate`) False: uniform on the unit sphere
        (Gaussian vectors normalized).

        Lambda_r is the primer's rate at departure (eq. (46): dLambda/dt = -Lambda_r), and
        a primer in orbit turns at about the orbit's rate (Lawden's primer of near-circular
        transfers rotates with the orbit): the solutions of the rendezvous and of Examples
        1-3 have |Lambda_r| / |Lambda| = 1.4, 1.03, 0.49 and 0.85 in canonical units. On the
        unit sphere that ratio is the ratio of two independent Gaussian norms, often far from
        1: with one free component of Lambda_r against two of Lambda (the optimum travel
        angle in 2-D), many starts have a primer that barely turns, and those are the starts
        that failed. Example 3, seed 12, on the sphere: of the 30 starts with |Lambda_r| <
        0.3 |Lambda|, 24 failed; of the other 70, one. A single rate (w = 1) served Examples
        2 and 3 better still (96 and 100 of 100 converged), but then none of Example 2's 100
        starts reached the manual's optimum, whose primer turns at half the orbit's rate;
        the band reaches it from 2, and a start that fails from its own rate is tried at the
        orbit's (:meth:`at_orbit_rate`; ``benchmarks/bench_starts.py``)."""
        k = len(self.direct) + int(multiplier)
        lv, lr = self._primer_blocks()
        if not ((self.orbit_rate if orbit_rate is None else orbit_rate) and lv and lr):
            v = rng.standard_normal((n, k))
        else:
            # start by start (a Gaussian vector, then its rate): the first m of n starts are
            # the m starts of the same seed, whatever n is
            v = np.empty((n, k))
            for i in range(n):
                v[i] = self._with_rate(rng.standard_normal(k), math.exp(rng.uniform(*np.log(ORBIT_RATE_BAND))))
        v /= np.linalg.norm(v, axis=1)[:, None]
        if multiplier:
            v[:, -1] = np.abs(v[:, -1])
        return v

    def direct_inputs(self, direction) -> dict:
        """A direction in canonical units as the direct costate inputs (SI; the costates that
        are not free, 0: the z components in 2-D, those eq. (68) fixes), and the cost
        multiplier ``smoothing.multiplier`` if the direction has one."""
        out = dict.fromkeys(DIRECT_COSTATES, 0.0)
        out.update({n: float(v) * self.units.costate_unit(n) for n, v in zip(self.direct, direction)})
        if len(direction) > len(self.direct):
            out[MULTIPLIER] = float(direction[len(self.direct)])
        return out

    def exact_start(self, model, values: dict) -> dict:
        """The direct costates of a smoothed solution (``values`` by name) scaled onto the unit
        sphere of the exact problem (the same ray: the same bang-bang trajectory)."""
        inputs = dict(model.case.inputs)
        inputs.update({n: v for n, v in values.items() if n in DIRECT_COSTATES})
        inputs.pop(MULTIPLIER, None)
        y0 = model.initial_state(inputs)
        size = costate_norm(CanonicalUnits.at(y0, model.environment(model._complete(inputs)).mu), y0)
        return {n: values[n] / size for n in self.direct}

    def toward_coasting(self, direction, k: int) -> np.ndarray:
        """The direction with lambda_m raised by 2^k - 1 (k = 1, 2, ...) and normalized again:
        kappa of eq. (47) falls everywhere, so the engine coasts more. A start whose first
        trajectory burns the vehicle out (a strong engine on a long flight: Example 1 burns
        1.7 times its mass at full thrust) is moved this way until it flies."""
        v = np.array(direction, dtype=float)
        v[self.direct.index("costate.lambda_m")] += 2.0 ** k - 1.0
        return v / np.linalg.norm(v)

    def _primer_blocks(self) -> tuple[list[int], list[int]]:
        """The indices of the free Lambda and Lambda_r in a direction."""
        return ([i for i, name in enumerate(self.direct) if name.startswith("costate.lambda_v.")],
                [i for i, name in enumerate(self.direct) if name.startswith("costate.lambda_r.")])

    def _with_rate(self, direction, rate: float) -> np.ndarray:
        """``direction`` with its Lambda_r rescaled to |Lambda_r| = rate |Lambda| (not normalized)."""
        lv, lr = self._primer_blocks()
        v = np.array(direction, dtype=float)
        size_v, size_r = np.linalg.norm(v[lv]), np.linalg.norm(v[lr])
        if lv and lr and size_r > 0.0:
            v[lr] *= rate * size_v / size_r
        return v

    def primer_rate(self, direction) -> float:
        """|Lambda_r| / |Lambda| of a direction (canonical units: in orbit rates at departure)."""
        lv, lr = self._primer_blocks()
        v = np.asarray(direction, dtype=float)
        size_v = float(np.linalg.norm(v[lv]))
        return float(np.linalg.norm(v[lr])) / size_v if size_v > 0.0 else math.inf

    def at_orbit_rate(self, direction) -> np.ndarray | None:
        """The start with its primer turning at the orbit's rate (|Lambda_r| = |Lambda|, the
        rest kept, normalized again), or None when it turns within 10 % of that already or
        cannot be rescaled. :func:`.multistart.solve_start`'s last resort: a start far from
        the orbit's rate that fails in every try (Example 3's starts below half the orbit's
        rate stall at local minima)."""
        rate = self.primer_rate(direction)
        if not (math.isfinite(rate) and rate > 0.0) or abs(math.log(rate)) < math.log(1.1):
            return None
        v = self._with_rate(direction, 1.0)
        return v / np.linalg.norm(v)

    def reflections(self, direction) -> list[np.ndarray]:
        """The start's three sign reflections of the primer: (-Lambda, -Lambda_r), then
        (Lambda, -Lambda_r), then (-Lambda, Lambda_r); lambda_m (and the cost multiplier)
        kept. Reversing Lambda points the first thrust the other way; reversing Lambda_r
        turns it the other way. Without coast arcs the family a start reaches is mostly
        fixed by these signs (:func:`.multistart.solve_start` tries them in turn)."""
        out = []
        for which in (("costate.lambda_v.", "costate.lambda_r."), ("costate.lambda_r.",), ("costate.lambda_v.",)):
            d = np.array(direction, dtype=float)
            for i, name in enumerate(self.direct):
                if name.startswith(which):
                    d[i] = -d[i]
            out.append(d)
        return out

    def costate_problem(self) -> tuple[Case, list[str]] | None:
        """Without coast arcs, the case's own problem split in two (:func:`.multistart.solve_start`):
        its costate unknowns for its end conditions on the adjoint (:data:`ADJOINT_CONDITIONS`:
        Example 2's (Lambda/lambda_m)_a = 0, eq. (69)) with the other unknowns held at the
        case's guesses; then all of them for all conditions, the state targets moved from
        where that solution ends to the case's. Returns (the first problem, the state
        targets' names), or None when the case's unknowns and conditions do not split so
        (as many costate unknowns as adjoint conditions, some of each kind)."""
        l1 = self.case.level1
        costates = [n for n in l1.vary if is_costate(n)]
        adjoint = tuple(m for m in l1.match if is_adjoint_condition(m.quantity))
        states = [m.quantity for m in l1.match if not is_adjoint_condition(m.quantity)]
        if self.normalized or l1.optimize or not costates or not states or len(costates) != len(adjoint):
            return None
        first = replace(l1, vary=tuple(costates), match=adjoint, start=None, solver=self.spec.solver)
        return replace(self.case, level1=first), states

    def thrust_input(self) -> tuple[str, float] | None:
        """Stage 1's thrust input (its name and the case's value, SI): what the homotopy's
        mission continuation (``level1.start.thrust_start``) scales; None when the case has
        no such input or solves for it (an unknown of the starts' problems)."""
        kind = self.case.stages[0].thrust_input
        name = next((n for n in (f"stage[1].{kind}", f"electric.{kind}") if n in self.case.inputs), None)
        if name is None or name in self.physical:
            return None
        return name, float(self.case.inputs[name])

    # -- problems ---------------------------------------------------------------------------
    def normalized_case(self, smoothing: str | None = None, epsilon: float = 1.0, multiplier: bool = True) -> Case:
        """The normalized problem: all free direct costates and the case's other unknowns
        (but the optimum vehicle parameters) for the case's end conditions (but their
        transversality conditions) and ``costate_norm`` = 1; with ``smoothing`` ("log" or
        "quadratic") the stages with coast arcs get the smoothed throttle at ``epsilon``, and
        with ``multiplier`` its cost multiplier nu0 is an unknown too (inside the norm, with
        the condition lambda_m(t_f) = nu0), else nu0 = 1."""
        case = self.case
        vary, match = self.direct + self.physical, self.match + (GAUGE_MATCH,)
        if smoothing and multiplier:  # the cost multiplier and the free final mass's transversality condition
            vary, match = self.direct + [MULTIPLIER] + self.physical, self.match + (EXCESS_MATCH, GAUGE_MATCH)
        l1 = replace(case.level1, vary=tuple(vary), match=match, start=None, solver=self.spec.solver, optimize=(),
                     partials="auto" if case.level1.optimize else case.level1.partials)
        inputs = {k: v for k, v in case.inputs.items() if k not in ALTERNATIVE_COSTATES}
        inputs.update(dict.fromkeys(DIRECT_COSTATES, 0.0))
        inputs["costate.lambda_v.x"] = 1.0  # a placeholder: every start sets its own
        stages = case.stages
        if smoothing:
            stages = tuple(replace(st, smoothing=smoothing) if st.steering == "optimal" and st.coast else st
                           for st in stages)
            inputs["smoothing.epsilon"] = epsilon
            if multiplier:  # else nu0 = 1, the control's default, outside the norm
                inputs[MULTIPLIER] = 1.0
        integrator = case.integrator
        if "error_test" in integrator.options:
            # Y(X) must not depend on whether partials are flown (NBODY's rule lets the
            # sensitivity columns of a wild start shrink the steps to nothing)
            integrator = PluginUse(integrator.name, MappingProxyType({**integrator.options, "error_test": "state"}))
        return replace(case, level1=l1, stages=stages, inputs=MappingProxyType(inputs),
                       costates=CostatesSpec("direct"), integrator=integrator)

    def own_case(self, solver=None) -> Case:
        """The case's own level-1 problem (its costate parameterization), to be started from
        :meth:`case_inputs`; with the starts' ``solver`` instead of the case's if given."""
        l1 = replace(self.case.level1, start=None)
        return replace(self.case, level1=replace(l1, solver=solver) if solver is not None else l1)

    # -- conversions ------------------------------------------------------------------------
    def case_inputs(self, model, direct: dict, neutral: bool = False) -> dict:
        """The case's own costate inputs for the direct costates ``direct`` (SI) at the
        departure of ``model`` (a flight model of the case or its normalized problem): the direct
        set itself, or the alternative set of eqs. (74)-(78) inverted. ``neutral``: the
        alternative costates the case does not vary keep their defaults (kappa0 = 0: without
        coast arcs lambda_m acts only as the flyby conditions' divisor)."""
        if self.case.costate_form == "direct":
            return dict(direct)
        inputs = dict(model.case.inputs)
        inputs.update(direct)
        y = model.initial_state(inputs)
        l1, l2 = y[ILV], y[ILV + 1]
        lam = math.hypot(l1, l2)
        m0, c = y[IM], y[IC]
        l4, l5 = y[ILR], y[ILR + 1]
        # eqs. (76)-(77) solved for psi_dot0 and kappa_dot0, (78) for kappa0, then scaled to lambda0 = 1
        alt = {"psi0": math.atan2(l2, l1), "psi_dot0": (l2 * l4 - l1 * l5) / lam ** 2,
               "kappa0": (c * lam / m0 - y[ILM]) / lam,
               "kappa_dot0": -(c / m0) * (l1 * l4 + l2 * l5) / lam ** 2, "lambda0": 1.0}
        if neutral:
            varied = set(self.case.level1.vary)
            alt = {k: (v if k in varied else ALTERNATIVE_DEFAULTS[k]) for k, v in alt.items()}
        return alt
