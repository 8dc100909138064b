"""The quantity catalogue: named, unit-carrying, documented addressable quantities.

NBODY addresses "any variable" by its location in COMMON (IA, IB, IAA, IBB, LOOKX,
NSWEEP; Tables II and III). Here each quantity has a name, an SI unit, the unit it is
shown and entered in (degrees for angles, as in NBODY's input), a description, the
NBODY COMMON location it replaces, and a typical scale (for finite-difference steps of
quantities whose value is zero). Level-1 ``vary``/``match``, events and the TUI refer to
quantities by name. Plugins add their own with :func:`register`.

Kinds:
* ``input``: set before a flight (vehicle, initial state, costates);
* ``state``: a compiled trajectory quantity, evaluated at any point (events) and at the
  end of the flight (level-1 end conditions), code into
  :mod:`workbench.kernels.trajectory_quantities`;
* ``vehicle``: computed from a whole flight (payload ratio, delta-v).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable

from .kernels import trajectory_quantities as tq


@dataclass(frozen=True)
class Quantity:
    name: str
    kind: str  # input | state | vehicle
    si_unit: str
    unit: str  # display / entry unit
    description: str
    nbody: str = ""  # FORTRAN name and COMMON location it replaces
    scale: float = 1.0  # typical magnitude (SI)
    code: int = -1  # compiled code (state quantities)
    path_angle: bool = False  # default weight 360 deg for a zero target, eq. (94)
    evaluate: Callable | None = None  # vehicle quantities: f(flight) -> SI value


_CATALOGUE: dict[str, Quantity] = {}
_ALIASES: dict[str, str] = {}
_STAGE_RE = re.compile(r"^stage\[(\d+)\]\.(\w+)$")


def register(q: Quantity, aliases: tuple[str, ...] = ()) -> Quantity:
    """Add a quantity (plugins call this at import)."""
    _CATALOGUE[q.name] = q
    for a in aliases:
        _ALIASES[a] = q.name
    return q


def canonical(name: str) -> str:
    return _ALIASES.get(name, name)


def get(name: str) -> Quantity:
    """A quantity by name or alias; stage quantities exist for every stage number."""
    name = canonical(name)
    if name in _CATALOGUE:
        return _CATALOGUE[name]
    m = _STAGE_RE.match(name)
    if m and f"stage[1].{m.group(2)}" in _CATALOGUE:
        base = _CATALOGUE[f"stage[1].{m.group(2)}"]
        return Quantity(name, base.kind, base.si_unit, base.unit,
                        base.description.replace("stage 1", f"stage {m.group(1)}"),
                        base.nbody, base.scale)
    raise KeyError(name)


def names(kind: str | None = None) -> list[str]:
    return [n for n, q in _CATALOGUE.items() if kind is None or q.kind == kind]


def all_quantities() -> list[Quantity]:
    return list(_CATALOGUE.values())


def aliases() -> dict[str, str]:
    return dict(_ALIASES)


def suggest(name: str, kind: str | None = None) -> str:
    """Text listing the valid names, for error messages."""
    return ", ".join(names(kind))


def _inp(name, si, unit, text, nbody="", scale=1.0, aliases=()):
    register(Quantity(name, "input", si, unit, text, nbody, scale), aliases)


def _st(name, code, si, unit, text, nbody="", scale=1.0, path_angle=False, aliases=()):
    register(Quantity(name, "state", si, unit, text, nbody, scale, code, path_angle), aliases)


# --- inputs: vehicle stages (TB, VMASS, ISP, TW, PFLOW) ------------------------------
_inp("stage[1].duration", "s", "s", "flight time of stage 1", "TB(i), 1-10", 1e6,
     ("duration", "flight_time"))
_inp("stage[1].mass", "kg", "kg", "initial mass of stage 1", "VMASS(i), 398-407", 1e3, ("mass0",))
_inp("stage[1].isp", "s", "s", "vacuum specific impulse of stage 1 (c = I g)", "ISP(i), 418-427",
     1e3, ("isp",))
_inp("stage[1].thrust_to_weight", "1", "1", "initial thrust-to-weight ratio f/(m0 g) of stage 1",
     "TW(i), 408-417", 1e-4, ("thrust_to_weight",))
_inp("stage[1].flow_rate", "kg/s", "kg/s", "initial propellant flow rate -mdot0 of stage 1",
     "PFLOW(i), 383-392", 1e-5, ("flow_rate",))

# --- inputs: initial state (R, V) --------------------------------------------------
for i, ax in enumerate("xyz"):
    _inp(f"initial.{ax}", "m", "m", f"initial position, {ax} component", f"R, {2167 + 2 * i}", 1e11)
for i, ax in enumerate("xyz"):
    _inp(f"initial.v{ax}", "m/s", "m/s", f"initial velocity, {ax} component", f"V, {2161 + 2 * i}", 1e4)

# --- inputs: costates (LAMDA) and the alternative set (PS, DPS, KAPPA, DKAPPA, LAM) ---
for i, ax in enumerate("xyz"):
    _inp(f"costate.lambda_v.{ax}", "kg s/m", "kg s/m",
         f"initial primer vector component lambda_{i + 1}", f"LAMDA({i + 1}), {347 + i}", 1.0,
         (f"lambda{i + 1}",))
for i, ax in enumerate("xyz"):
    _inp(f"costate.lambda_r.{ax}", "kg/m", "kg/m",
         f"initial position adjoint component lambda_{i + 4}", f"LAMDA({i + 4}), {350 + i}", 1e-6,
         (f"lambda{i + 4}",))
_inp("costate.lambda_m", "1", "1", "initial mass adjoint lambda_m = lambda_7", "LAMDA(7), 353", 10.0,
     ("lambda7",))
_inp("psi0", "rad", "deg", "initial thrust angle from the x axis, eq. (74)-(75)", "PS, 343", 1.0)
_inp("psi_dot0", "rad/s", "deg/s", "initial thrust-angle rate, eqs. (76)-(77)", "DPS, 344", 1e-6)
_inp("kappa0", "1", "1", "initial switching function, eq. (78)", "KAPPA, 345", 10.0)
_inp("kappa_dot0", "1/s", "1/s", "initial switching-function rate, eqs. (76)-(77)", "DKAPPA, 346", 1e-6)
_inp("lambda0", "kg s/m", "kg s/m", "initial primer magnitude (a scale factor)", "LAM, 357", 1.0)

# --- trajectory (state) quantities ---------------------------------------------------
_st("time", tq.Q_TIME, "s", "s", "flight time", "TIME, 18", 1e6, aliases=("t",))
_st("r", tq.Q_R, "m", "m", "distance from the central body", "RADIUS 480, RMAG(1) 1255", 1e11,
    aliases=("radius",))
_st("v", tq.Q_V, "m/s", "m/s", "speed (with an analytic capture, the modified speed of eq. (62))",
    "VEL, 493", 1e4, aliases=("speed",))
_st("gamma", tq.Q_GAMMA, "rad", "deg", "path angle above the local horizontal", "PATH, 479", 1.0,
    path_angle=True, aliases=("path_angle",))
_st("theta", tq.Q_THETA, "rad", "deg", "travel angle from the x axis, counting revolutions",
    "THETA, 485", 1.0)
for i, ax in enumerate("xyz"):
    _st(ax, tq.Q_X + i, "m", "m", f"position, {ax} component", f"{ax.upper()}, {487 + i}", 1e11)
for i, ax in enumerate("xyz"):
    _st(f"v{ax}", tq.Q_VX + i, "m/s", "m/s", f"velocity, {ax} component", f"V{ax.upper()}, {490 + i}", 1e4)
_st("mass", tq.Q_MASS, "kg", "kg", "vehicle mass", "RMASS, 2159", 1e3)
_st("kappa", tq.Q_KAPPA, "1", "1", "switching function kappa = c lambda/m - lambda_m, eq. (47)",
    "CAPPA", 10.0)
_st("kappa_dot", tq.Q_KAPPA_DOT, "1/s", "1/s", "rate of kappa, eq. (84)", "DCAPPA", 1e-6)
_st("energy", tq.Q_ENERGY, "m^2/s^2", "m^2/s^2", "two-body energy per unit mass", "ENERGY, 462", 1e8)
_st("lambda", tq.Q_LAMBDA, "kg s/m", "kg s/m", "primer magnitude |Lambda|", "", 1.0)
_st("lambda_m", tq.Q_LAMBDA_M, "1", "1", "mass adjoint lambda_m", "L7", 10.0)
_st("psi", tq.Q_PSI, "rad", "deg", "thrust (primer) angle from the x axis", "PSI", 1.0)
_st("psi_dot", tq.Q_PSI_DOT, "rad/s", "deg/s", "rate of the primer angle", "DPSI, 478", 1e-6)
_st("altitude", tq.Q_ALTITUDE, "m", "m", "distance above the central body's reference radius",
    "ALT, 1263", 1e5)
for i, ax in enumerate("xyz"):
    _st(f"primer_over_lambda_m.{ax}", tq.Q_LV_OVER_LM_X + i, "kg s/m", "kg s/m",
        f"(Lambda/lambda_m), {ax} component: the flyby condition of eq. (69)",
        f"{363 + i}" if i < 2 else "", 0.1)


# --- vehicle quantities (from a whole flight) ----------------------------------------
def _veh(name, si, unit, text, nbody, fn, scale=1.0):
    register(Quantity(name, "vehicle", si, unit, text, nbody, scale, evaluate=fn))


_veh("final_mass", "kg", "kg", "mass at the end of the flight", "RMASS, 2159",
     lambda f: f.final_mass, 1e3)
_veh("mass_ratio", "1", "1", "final over initial mass, all stages", "TOTAL MASS RATIO",
     lambda f: f.final_mass / f.initial_mass)
_veh("payload_ratio", "1", "1",
     "payload ratio (final over initial mass when no net-mass model is given)", "PAYLOAD, 437",
     lambda f: f.payload_ratio)
_veh("delta_v", "m/s", "m/s", "ideal velocity increment, sum over stages of c ln(m_start/m_end)",
     "DELV", lambda f: f.delta_v, 1e4)
