"""MAESTRO mode 5, midcourse verification (MCVERF, CR-132910 l. 4608-4676; inventory 2.5):
the midcourse correction of a guidance solution flown as a burn of finite length by the
engine itself, then on to closest approach of the target.

The case's coast is flown to ignition, half the burn time before the execution time; from
there a two-stage flight of the same force model: the midcourse motor (the chemical
propulsion at ASPMC and the motor's flow rate) thrusting along the impulsive correction's
direction, held inertially fixed (``steering: inertial``, the spin axis of a spin-stabilized
craft; :mod:`wb_builtin.controls.inertial`) for the burn time of BURND, then the coast to
closest approach. The block gives the conditions at ignition (time, state, mass, the
thrust's right ascension and declination in the case's frame) and at burnout, the fuel
spent, and the state and constraints at closest approach, with their shifts from the
impulsive answer, and the tracking stations' view at ignition (:func:`.post.station_views`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from workbench.plugin import IR, IV

from .common import G0, vec
from .post import station_views


def burn_case(case, coast_after: bool = True):
    """The case with its single coast replaced by the burn (inertially fixed thrust, from a
    Cartesian state) and, with ``coast_after``, the coast after it; without, the burn alone
    and no approach stop (a retro burns through periapsis). The numbers are inputs of
    :meth:`EngineBurn.fly`."""
    from workbench.case.model import InitialSpec, StageSpec

    burn = StageSpec(index=1, thrust_input="flow_rate", mass_input="set", steering="inertial")
    if coast_after:
        coast = StageSpec(index=2, thrust_input="none", mass_input="continuous", steering="none")
        return replace(case, stages=(burn, coast), initial=InitialSpec())
    return replace(case, stages=(burn,), initial=InitialSpec(), forces=tuple(f for f in case.forces
                                                                            if f.name != "approach"))


class EngineBurn:
    """The engine's flight of a finite burn with the thrust held inertially fixed, from a
    state at ignition: to closest approach (the midcourse), or to burnout (``coast_after``
    false: the retro). One compiled model per mode run."""

    def __init__(self, case, registry, target: str, coast_after: bool = True):
        from workbench.engine.flight import FlightModel

        self.case = burn_case(case, coast_after)
        self.coast_after = coast_after
        self.model = FlightModel(self.case, registry)
        self.inputs = dict(case.inputs)
        self.target = target
        self.central = case.central_body
        self.epoch = float(self.inputs.get("epoch", 0.0))
        self.duration = float(self.inputs["stage[1].duration"])

    def fly(self, t_ig: float, y_ig, direction, t_b: float, isp: float, flow_rate: float):
        """The flight from ``y_ig`` (r, v, m) at ``t_ig`` (s from the case's start): the burn
        of ``t_b`` s along ``direction`` at ``isp`` and ``flow_rate``, then the coast."""
        u = np.asarray(direction, float) / np.linalg.norm(direction)
        inputs = dict(self.inputs)
        for k, ax in enumerate("xyz"):
            inputs[f"initial.{ax}"], inputs[f"initial.v{ax}"] = float(y_ig[k]), float(y_ig[3 + k])
        inputs.update({"epoch": self.epoch + t_ig, "stage[1].duration": t_b, "stage[1].mass": float(y_ig[6]),
                       "stage[1].isp": isp, "stage[1].flow_rate": flow_rate,
                       "stage[1].right_ascension": math.atan2(u[1], u[0]),
                       "stage[1].declination": math.asin(max(-1.0, min(1.0, u[2])))})
        if self.coast_after:
            inputs.update({"stage[2].duration": self.duration - t_ig - t_b, "stage[2].isp": 1.0})
        return self.model.fly(inputs), inputs


def verify_engine(coast, spec: dict, dv, t_b: float, impulsive: dict, measures) -> dict:
    """Mode 5 on the engine for the correction ``dv`` (m/s) of burn time ``t_b`` (s) centred
    on ``coast.t_exec``; ``impulsive`` the impulsive answer's constraints, ``measures`` the
    mode's (spec, mu, rel, v_rel, t) -> constraints."""
    t_ig = coast.t_exec - 0.5 * t_b
    if t_ig < 0.0:
        raise ValueError(f"verification: the burn of {t_b:.6g} s centred on {coast.t_exec:g} s starts before the case")
    y_ig = coast.state_at(t_ig)
    eng = coast.engine_burn()
    f, inputs = eng.fly(t_ig, y_ig, dv, t_b, spec["isp"], spec["flow_rate"])
    coast.flights += 1
    if not f.ok or not len(f.event_times("closest-approach")):
        raise ValueError(f"verification: the engine's finite burn does not reach closest approach ({f.message})")
    burnout = f.stages[0]
    t_ca = t_ig + f.final_t
    xb = coast.state_of_target(coast.epoch + t_ca)
    rel, v_rel = f.final_y[IR:IR + 3] - xb[:3], f.final_y[IV:IV + 3] - xb[3:]
    m = measures(spec, coast.mu_t, rel, v_rel, t_ca)
    c = G0 * spec["isp"]
    return {"ignition_time": t_ig, "burnout_time": t_ig + t_b, "burn_time": t_b,
            "ignition_state": vec(y_ig[:6]), "mass_at_ignition": float(y_ig[6]),
            "thrust_right_ascension": inputs["stage[1].right_ascension"],
            "thrust_declination": inputs["stage[1].declination"],
            "mass_at_burnout": float(burnout.m_end), "fuel": float(y_ig[6] - burnout.m_end),
            "delta_v": c * math.log(float(y_ig[6]) / float(burnout.m_end)),
            "stations_at_ignition": station_views(coast, t_ig, y_ig[:3], y_ig[3:6]),
            "closest_approach_time": t_ca, "closest_approach_state": vec(np.concatenate([rel, v_rel])),
            "achieved": m,
            "shift": {k: m[k] - impulsive[k] for k in ("b_t", "b_r", "radius_at_closest_approach", "inclination",
                                                       "flight_time")},
            "model": "the engine: the case's forces, the midcourse motor thrusting along DV held inertially fixed"}
