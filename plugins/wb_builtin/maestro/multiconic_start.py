"""The midcourse targeting's first pass on multiconic trajectories (MAESTRO's KMETHP = 6,
CR-132910 MDCORS l. 4781; inventory 2.3 (c)): "The initial estimate of DV is obtained using
trajectory method KMETHP, which should be set to 6 for multi-conic for translunar
trajectories. If ... KMETH != KMETHP, the initial estimate of DV is used to re-start the
KMETH targeting procedure. It should never be necessary to re-generate gradients for this
additional targeting."

:class:`MulticonicCoast` is the midcourse mode's :class:`~.midcourse.Coast` with its flights
after the execution state replaced by :func:`workbench.multiconic.propagate` (the case's
central body, its ``n-body`` bodies with the target as the secondary, the ``oblate-earth``
term's J2 when the case has one). Closest approach is the least target distance of the
multiconic steps, refined on the osculating conic about the target (the multiconic's own
model of the secondary's pull near it): the root of r . v between the neighbouring steps.
The precise targeting then starts from the multiconic answer and its partials
(``solve(..., start=(dv, G))``).

SI: m, m/s, s.
"""

from __future__ import annotations

import math

import numpy as np

from .midcourse import Coast


class MulticonicCoast(Coast):
    """The coast of ``coast`` (the precise one, whose model, epoch and target it shares),
    flown by the multiconic method in steps of ``step`` s after the execution state."""

    def __init__(self, coast: Coast, step: float):  # noqa: D107 - shares the precise coast's set-up
        from ..multiconic import bodies_and_j2

        self.__dict__.update(coast.__dict__)
        self.flights, self.step = 0, float(step)
        case = coast.case
        nb = next((f for f in case.forces if f.name == "n-body"), None)
        if nb is None or self.target not in nb.options.get("bodies", ()):
            raise ValueError(f"first_method: multiconic needs the target {self.target!r} among an n-body term's "
                             "bodies (the multiconic's secondary)")
        self.bodies, self.j2 = bodies_and_j2(case, oblateness=self.central == "earth")
        self.mu_c = coast.model.environment(coast.inputs).mu

    def _ephemeris(self, body: str, t: float) -> np.ndarray:
        return np.asarray(self.model.body_state(body, self.central, self.epoch + t), dtype=float)

    def _propagate(self, y, t_from: float, t_to: float):
        from workbench import multiconic

        self.flights += 1
        return multiconic.propagate(self.mu_c, np.asarray(y[:6], float), t_to, self.step, self.bodies,
                                    self._ephemeris, secondary=self.target, j2=self.j2, t0=t_from)

    def state_at(self, t: float, y=None, t_from: float = 0.0):
        if y is None or t == t_from:
            return super().state_at(t, y, t_from)  # the case's own (precise) coast up to the execution state
        _, states = self._propagate(y, t_from, t)
        return np.concatenate([states[-1], [y[6]]])

    def arrive(self, y_exec, dv, t_from: float | None = None):
        """The target-relative state and time of closest approach after the impulse ``dv``,
        on the multiconic trajectory; None when it does not pass a least distance before the
        stage's end."""
        from scipy.optimize import brentq

        from workbench.astro import kepler

        t_from = self.t_exec if t_from is None else t_from
        y = np.array(y_exec, float)
        y[3:6] += dv
        times, states = self._propagate(y, t_from, self.duration)
        rel = np.array([states[k] - self._ephemeris(self.target, times[k]) for k in range(len(times))])
        k = int(np.argmin(np.linalg.norm(rel[:, :3], axis=1)))
        if k == 0 or k == len(times) - 1:
            return None
        r0, v0 = rel[k, :3], rel[k, 3:]

        def radial(dt):
            r, v = kepler(self.mu_t, r0, v0, dt)
            return float(r @ v)

        lo, hi = times[k - 1] - times[k], times[k + 1] - times[k]
        if not radial(lo) < 0.0 < radial(hi):
            return None
        dt = brentq(radial, lo, hi, xtol=1e-6)
        r, v = kepler(self.mu_t, r0, v0, dt)
        return r, v, float(times[k] + dt)


def first_pass(coast: Coast, spec: dict, solve, y_exec=None) -> tuple[dict, tuple]:
    """MDCORS's first pass: the targeting of ``spec``'s law on multiconic flights (step
    ``spec['multiconic_step']``) from the precise execution state; returns (the first
    pass's summary, the start (DV, partials) of the precise targeting)."""
    mc = MulticonicCoast(coast, spec["multiconic_step"])
    y = coast.execution_state() if y_exec is None else np.asarray(y_exec, float)
    one = dict(spec)
    one["first_method"], one["verify"], one["probability"] = "case", False, 0.0
    block = solve(mc, one, y_exec=y)
    summary = {"method": "multiconic", "step": mc.step, "converged": block["converged"], "trials": block["trials"],
               "flights": mc.flights, "dv": block["dv"], "dv_size": block["dv_size"],
               "achieved": {k: block["achieved"][k] for k in ("radius_at_closest_approach", "inclination",
                                                                "flight_time", "b_t", "b_r")}}
    G = None if block.get("partials") is None else np.asarray(block["partials"], float)
    if not block["converged"] or G is None or not np.all(np.isfinite(G)) or not math.isfinite(block["dv_size"]):
        return summary, None
    return summary, (np.asarray(block["dv"], float), G)
