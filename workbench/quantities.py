"""The quantity catalogue: named, unit-carrying, documented addressable quantities.

NBODY addresses "any variable" by its location in COMMON (IA, IB, IAA, IBB, LOOKX,
NSWEEP; Tables II and III). Here each quantity has a name, an SI unit, the unit it is
shown and entered in (degrees for angles, as in NBODY's input), a description, the
NBODY COMMON location it replaces, and a typical scale (for finite-difference steps of
quantities whose value is zero). Level-1 ``vary``/``match``, events and the TUI refer to
quantities by name. Plugins add their own with :func:`register`.

Kinds:
* ``input``: set before a flight (vehicle, initial state, costates);
* ``state``: a compiled trajectory quantity (a numba kernel and an optional gradient,
  :class:`workbench.plugin.QuantityDecl`), evaluated at any point (events) and at the end
  of the flight (level-1 end conditions). Plugins register them through the entry-point
  group ``workbench.quantities`` (a tuple of declarations), built-ins included;
* ``vehicle``: computed from a whole flight (payload ratio, delta-v);
* ``target``: ``target.<q>``, the level-1 target of the matched quantity ``q`` (DESIRE),
  set by sweeps and level 2 (e.g. ``target.r`` in Example 1's multidimensional sweep).
"""

from __future__ import annotations

import re
import warnings
from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Quantity:
    name: str
    kind: str  # input | state | vehicle
    si_unit: str
    unit: str  # display / entry unit
    description: str
    nbody: str = ""  # FORTRAN name and COMMON location it replaces
    scale: float = 1.0  # typical magnitude (SI)
    decl: object = None  # state quantities: the plugin's QuantityDecl (kernels, owner, services)
    path_angle: bool = False  # default weight 360 deg for a zero target, eq. (94)
    evaluate: Callable | None = None  # vehicle quantities: f(flight) -> SI value

    @property
    def time_like(self) -> bool:
        """Not a function of the final state alone (no gradient for integrated partials)."""
        return self.name == "time"


_CATALOGUE: dict[str, Quantity] = {}
_ALIASES: dict[str, str] = {}
_STAGE_RE = re.compile(r"^stage\[(\d+)\]\.(\w+)$")
# ``target.<quantity>``: the level-1 target of a matched quantity (NBODY's DESIRE array,
# COMMON 866-875), addressable by sweeps and level 2 like an input (l. 1179, eq. (135)).
TARGET_PREFIX = "target."


def register(q: Quantity, aliases: tuple[str, ...] = ()) -> Quantity:
    """Add a quantity (plugins call this at import)."""
    _CATALOGUE[q.name] = q
    for a in aliases:
        _ALIASES[a] = q.name
    return q


def canonical(name: str) -> str:
    return _ALIASES.get(name, name)


_FORCE_RE = re.compile(r"^forces\.([\w-]+)(?:\[(\d+)\])?\.(\w+)$")


def get(name: str, registry=None) -> Quantity:
    """A quantity by name or alias; stage quantities exist for every stage number, and every
    float option of a force plugin (of ``registry``, default the installed plugins) is the
    input ``forces.<plugin>.<option>``."""
    name = canonical(name)
    if name in _CATALOGUE:
        return _CATALOGUE[name]
    m = _FORCE_RE.match(name)
    if m:
        return _force_option(name, m.group(1), m.group(3), registry)
    m = _STAGE_RE.match(name)
    if m and f"stage[1].{m.group(2)}" in _CATALOGUE:
        base = _CATALOGUE[f"stage[1].{m.group(2)}"]
        return Quantity(name, base.kind, base.si_unit, base.unit,
                        base.description.replace("stage 1", f"stage {m.group(1)}"),
                        base.nbody, base.scale)
    if name.startswith(TARGET_PREFIX):
        base = get(name[len(TARGET_PREFIX):])
        if base.kind in ("state", "vehicle"):
            return Quantity(TARGET_PREFIX + base.name, "target", base.si_unit, base.unit,
                            f"level-1 target (desired value) of {base.name}", "DESIRE(i), 866-875",
                            base.scale, path_angle=base.path_angle)
    raise KeyError(name)


def _force_option(name: str, plugin: str, option: str, registry=None) -> Quantity:
    """The input quantity of a force plugin's float option (SI; its unit from the option)."""
    from .registry import default_registry
    from .errors import PluginError
    from .units import UnitError, si_unit_of

    try:
        cls = (registry or default_registry()).get("forces", plugin)
    except PluginError:
        raise KeyError(name) from None
    opt = next((o for o in getattr(cls, "options", ()) if o.name == option and o.type is float), None)
    if opt is None:
        raise KeyError(name)
    unit = opt.unit or "1"
    try:
        si = si_unit_of(unit)
    except (UnitError, ValueError):
        si = unit
    default = opt.default if isinstance(opt.default, (int, float)) else 0.0
    return Quantity(name, "input", si, unit, f"option {option} of the {plugin} force: {opt.description}",
                    "", abs(default) or 1.0)


def names(kind: str | None = None) -> list[str]:
    return [n for n, q in _CATALOGUE.items() if kind is None or q.kind == kind]


def all_quantities() -> list[Quantity]:
    return list(_CATALOGUE.values())


def aliases() -> dict[str, str]:
    return dict(_ALIASES)


def suggest(kind: str | None = None) -> str:
    """Text listing the valid names, for error messages."""
    return ", ".join(names(kind))


def _inp(name, si, unit, text, nbody="", scale=1.0, aliases=()):
    register(Quantity(name, "input", si, unit, text, nbody, scale), aliases)


def register_state(decl) -> Quantity:
    """A compiled trajectory quantity from a plugin's QuantityDecl."""
    return register(Quantity(decl.name, "state", decl.si_unit, decl.unit, decl.description, decl.nbody,
                             decl.scale, decl, decl.path_angle), tuple(decl.aliases))


def load_providers() -> None:
    """Register the quantities of every ``workbench.quantities`` entry point; a broken
    provider warns and is skipped."""
    from .registry import entry_points

    for ep in entry_points(group="workbench.quantities"):
        try:
            decls = ep.load()
            for decl in decls:
                register_state(decl)
        except Exception as exc:  # a broken third-party plugin must not stop the program
            warnings.warn(f"quantity plugin {ep.name!r} ({ep.value}) failed to load: {exc}", stacklevel=2)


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

# --- inputs: the initial state as orbit elements (MODEI = -1, 1; l. 1375-1383, sketch (g)) ---
for _key, _si, _unit, _text, _nbody, _scale in (
        ("eccentricity", "1", "1", "eccentricity e", "E", 0.1),
        ("argument_of_pericenter", "rad", "deg", "argument of pericenter omega", "OMEGA", 1.0),
        ("node", "rad", "deg", "longitude of the ascending node Omega", "NODE", 1.0),
        ("inclination", "rad", "deg", "inclination i to the reference plane", "INCL", 1.0),
        ("mean_anomaly", "rad", "deg", "mean anomaly M", "MA", 1.0),
        ("semilatus_rectum", "m", "m", "semilatus rectum p", "RECTUM", 1e10)):
    _inp(f"elements.{_key}", _si, _unit, f"initial orbit element: {_text}", _nbody, _scale)

# --- inputs: the solar system (epochs as TDB seconds past J2000, workbench.epochs) -------
_inp("epoch", "s", "d", "departure epoch, TDB past J2000 (the case's epoch: an ISO date or DTOFFJ + TOFFT)",
     "DTOFFJ, 11", 1e8, ("departure_epoch",))
_inp("departure.distance", "m", "m", "EPHEM departure: distance ahead of the departure body along its velocity "
     "(a sphere-of-influence start keeps the body's attraction finite)", "", 1e9)
_inp("departure.speed", "m/s", "m/s", "EPHEM departure: excess speed along the departure body's velocity", "", 1e3)
_inp("origin.body", "1", "1", "body the coordinates are centred on after an origin shift (NUMBOD index: "
     "1 Sun ... 11 Earth, 12 Moon); set by the flight, not by cases", "", 1.0)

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
_inp("smoothing.epsilon", "1", "1", "smoothing parameter epsilon of the smoothed throttle (the homotopy's "
     "continuation parameter; 0 is the bang-bang engine)", "", 1.0)
_inp("smoothing.multiplier", "1", "1", "cost multiplier nu0 of the smoothed fuel-optimal problem: "
     "lambda_m(t_f) = nu0", "", 1.0)

# --- launch vehicles: Earth-fixed start, stage extras, atmospheric flight -----------------
_EF = (("latitude", "rad", "deg", "launch-site north latitude phi (geocentric)", "LAT, 45", 1.0),
       ("longitude", "rad", "deg", "launch-site east longitude (Greenwich at t = 0)", "LONG, 46", 1.0),
       ("azimuth", "rad", "deg", "launch azimuth sigma, east of north", "AZI, 47", 1.0),
       ("elevation", "rad", "deg", "elevation gamma of the relative velocity after the vertical rise",
        "ELEV, 48", 1.0),
       ("speed", "m/s", "m/s", "Earth-relative speed at lift-off", "VEL0, 49", 1e2),
       ("altitude", "m", "m", "lift-off altitude above the reference sphere a_e", "ALT0, 50", 1e2),
       ("vertical_rise", "s", "s", "duration t_v of the closed-form vertical rise, eqs. (128)-(131)",
        "TKICK, 51", 10.0))
for key, si, unit, text, nbody, scale in _EF:
    _inp(f"earth_fixed.{key}", si, unit, text, nbody, scale)
_inp("stage[1].reference_area", "m^2", "m^2", "aerodynamic reference area S_ref of stage 1",
     "REFA(i), 1265-1274", 10.0)
_inp("stage[1].exit_area", "m^2", "m^2", "engine exit area A_e of stage 1 (thrust loss p A_e)",
     "AEXIT(i), 1282-1291", 1.0)
_inp("stage[1].mass_drop", "kg", "kg", "mass dropped between the previous stage and stage 1",
     "VMASS(i) < 0, 398-407", 1e3)
_inp("stage[1].right_ascension", "rad", "deg", "right ascension of stage 1's inertially fixed thrust "
     "(steering: inertial; MAESTRO's RAI)", "", 1.0)  # no NBODY location: MAESTRO's input 47
_inp("stage[1].declination", "rad", "deg", "declination of stage 1's inertially fixed thrust "
     "(steering: inertial; MAESTRO's DECI)", "", 1.0)
_inp("stage[1].engine_specific_weight", "1", "1", "engine mass of stage 1 per unit of its "
     "thrust weight f/g (adds to the structure factor)", "", 0.1)
_inp("vehicle.tankage_factor", "1", "1", "tankage factor k_t: tank mass per propellant mass, eq. (9)",
     "KE, 396", 0.1)
_inp("vehicle.structure_factor", "1", "1", "structure factor k_s: structure over lift-off mass, eq. (10)",
     "STRUCT, 446", 0.1)


# --- trajectory quantities: the providers' compiled kernels (built-ins and plugins), registered
# before the vehicle quantities so that a COMMON location names the state quantity first
load_providers()


# --- vehicle quantities (from a whole flight) ----------------------------------------
def _veh(name, si, unit, text, nbody, fn, scale=1.0):
    register(Quantity(name, "vehicle", si, unit, text, nbody, scale, evaluate=fn))


_veh("final_mass", "kg", "kg", "mass at the end of the flight", "RMASS, 2159",
     lambda f: f.final_mass, 1e3)
_veh("mass_ratio", "1", "1", "final over initial mass, all stages", "TOTAL MASS RATIO",
     lambda f: f.final_mass / f.initial_mass)
_veh("payload_ratio", "1", "1",
     "payload ratio m_n/m0: final over initial mass less tankage k_t m_p and structure k_s "
     "(eqs. (2), (9), (10); launch vehicles l. 300-302); with the electric-spacecraft model the "
     "net mass over the launch vehicle's reference mass m_n/m_ref, eq. (15)", "PAY, 437",
     lambda f: f.payload_ratio)
_veh("delta_v", "m/s", "m/s", "ideal velocity increment, sum over stages of c ln(m_start/m_end)",
     "DELV, 477", lambda f: f.delta_v, 1e4)


def _costate_norm(flight) -> float:
    from .engine.canonical import CanonicalUnits, costate_norm
    from .kernels.layout import P_MU

    y0 = flight.y[0]
    return costate_norm(CanonicalUnits.at(y0, float(flight.params[0][P_MU])), y0,
                        flight.inputs.get("smoothing.multiplier", 0.0))


_veh("costate_norm", "1", "1", "size of the adjoint vector (Lambda, Lambda_r, lambda_m) at departure in "
     "canonical units (M/V, M/L, 1; L = |R_0|, V = sqrt(mu/L), M = m_0), with the cost multiplier nu0 of "
     "a smoothed problem: 1 on the unit sphere of costates: auto", "", _costate_norm)


# --- electric spacecraft (workbench.engine.electric_vehicle; l. 1294-1357) -----------------
_inp("electric.power", "W", "kW", "electric power at 1 AU P_r (stage 1's thrust input, eq. (7))",
     "POWER, 397", 1e4)
_inp("electric.reference_mass", "kg", "kg", "reference mass m_ref: the launch vehicle's payload in "
     "the parking orbit, eqs. (15)-(16)", "BOOSTM, 382", 1e4)
_inp("electric.alpha_ps", "kg/W", "kg/kW", "specific mass of the electric propulsion system, eq. (3)",
     "ALFPOW, 379", 0.03)
_inp("electric.efficiency_b", "1", "1", "efficiency factor b of eq. (4)", "BE, 380", 1.0)
_inp("electric.efficiency_d", "m/s", "m/s", "efficiency factor d of eq. (4)", "DE, 381", 1e4)
_inp("launch.speed", "m/s", "m/s", "launch-vehicle burnout speed v_l, eqs. (16), (59)", "VB1, 429", 1e4)
_inp("launch.soi_ratio", "1", "1", "departure sphere-of-influence radius over launch radius r_s,d/r_l",
     "RRAT1, 466", 100.0)
_inp("launch.circular_speed", "m/s", "m/s", "circular speed of the parking orbit v_c,l", "VC1, 464", 1e4)
_inp("launch.exhaust_speed", "m/s", "m/s", "launch-vehicle curve-fit parameter c_l, eq. (16)",
     "VJET1, 431", 1e3)
_inp("launch.k", "1", "1", "launch-vehicle curve-fit parameter k_l, eq. (16)", "K1, 394", 0.1)
_inp("spiral.circular_speed", "m/s", "m/s", "circular speed of the orbit the escape spiral starts from, "
     "eqs. (19), (55)", "VC1, 464", 1e4)
_inp("capture.speed", "m/s", "m/s", "planetocentric periapsis speed before the retrofire v_r, eqs. (14), (63)",
     "VB2, 430", 1e4)
_inp("capture.soi_ratio", "1", "1", "arrival sphere-of-influence radius over periapsis radius r_s,a/r_r",
     "RRAT2, 467", 100.0)
_inp("capture.circular_speed", "m/s", "m/s", "circular speed at the capture periapsis v_c,r", "VC2, 465", 1e4)
_inp("capture.exhaust_speed", "m/s", "m/s", "retro exhaust speed c_r, eq. (11)", "VJET2, 432", 1e3)
_inp("capture.tankage_factor", "1", "1", "retro tankage factor k_rt, eq. (12)", "K2, 395", 0.1)
_inp("capture.eccentricity", "1", "1", "eccentricity e_r of the capture orbit, eq. (14)", "ECC2, 461", 1.0)


def _el(attr):
    """A vehicle quantity from the flight's electric summary (NaN without the model)."""
    def f(flight):
        e = getattr(flight, "electric", None)
        return attr(e) if e is not None else float("nan")
    return f


_veh("net_mass_ratio", "1", "1", "net spacecraft mass over the initial mass m_n/m0, eq. (2)", "ML/M1",
     _el(lambda e: e.budget.m_n))
_veh("net_mass", "kg", "kg", "net spacecraft mass m_n (gross payload), eq. (1)", "",
     _el(lambda e: e.budget.m_n * e.m0), 1e3)
_veh("propulsion_mass_ratio", "1", "1", "propulsion-system mass over the initial mass m_ps/m0, eq. (3)",
     "MPP/M1", _el(lambda e: e.budget.m_ps))
_veh("launch_mass_ratio", "1", "1", "initial spacecraft mass over the reference mass m0/m_ref, "
     "eq. (16) or (19)", "M1/M0", _el(lambda e: e.m0_mref))
_veh("efficiency", "1", "1", "thruster efficiency eta(c), eq. (4)", "ETAPOW, 435", _el(lambda e: e.eta))
_veh("jet_power", "W", "kW", "initial jet power eta P_r = -mdot0 c^2/2 at 1 AU", "PJ",
     _el(lambda e: e.jet_power), 1e4)
_veh("launch.soi_speed", "m/s", "m/s", "speed at the departure sphere of influence v_s,d, eq. (59)",
     "VSPH1", _el(lambda e: e.v_sd), 1e3)
_veh("capture.soi_speed", "m/s", "m/s", "speed at the arrival sphere of influence v_s,a, eq. (63)",
     "VSPH2", _el(lambda e: e.v_sa), 1e3)
_veh("capture.delta_v", "m/s", "m/s", "impulsive retro speed change dv_r, eq. (14)", "",
     _el(lambda e: e.dv_r), 100.0)
_veh("spiral_time", "s", "d", "duration of the analytic escape spiral t_s, eq. (55)", "TSPIR",
     _el(lambda e: e.t_spiral), 1e6)
_veh("mission_time", "s", "d", "flight time plus the escape spiral's time", "TMISSION",
     _el(lambda e: e.mission_time), 1e7)
_veh("capsule_ratio", "1", "1", "net mass over the reference mass if the propulsion system and tankage "
     "are jettisoned before the retro (j = 1)", "CAPSML/M0", _el(lambda e: e.capsule_ratio))
for _key, _text, _nbody in (
        ("flow_rate", "optimum initial flow rate (or thrust-to-weight ratio, or power), T_mdot0 of eq. (70a)",
         "TRAA, 360"),
        ("isp", "optimum exhaust speed (specific impulse), T_c of eq. (70b)", "TRAC, 359"),
        ("launch_speed", "optimum launch speed v_l, T_vl of eq. (70c)", "TRAVB1, 361"),
        ("retro_speed", "optimum retro speed v_r, T_vr of eq. (70d)", "TRAVB2, 362")):
    _veh(f"transversality.{_key}", "1", "1", f"transversality condition for the {_text}: 0 at the optimum",
         _nbody, _el(lambda e, k=_key: e.transversality[k]))
