"""Case-file sections of NBODY's electric spacecraft (TN D-7543, l. 1294-1357).

Called by :mod:`workbench.case.loader` with its error context, so that every message
names the file, line, key path, the bad value and what is allowed:

* ``vehicle.electric``: ``power`` (POWER, kW; stage 1's thrust input, eq. (7)), ``solar``
  (SOLAR, eq. (8)), ``tankage`` (KE, eq. (9)), ``structure`` (STRUCT, eq. (10)),
  ``alpha_ps`` (ALFPOW, kg/kW, eq. (3)), ``efficiency: {b, d}`` (BE, DE, eq. (4)),
  ``jettison`` (DISPO, j of eqs. (11), (71)), ``reference_mass`` (BOOSTM, m_ref);
* ``vehicle.launch`` (VB1, RRAT1, VC1, VJET1, K1; eqs. (15)-(18), (58)-(59)): ``speed``,
  ``soi_ratio`` (r_s,d / r_l, as Table III and the examples enter RRAT1), ``circular_speed``,
  ``exhaust_speed`` (c_l), ``k`` (k_l);
* ``vehicle.spiral`` (SPIR, VC1; eqs. (19), (20), (55)): ``circular_speed``;
* ``vehicle.capture`` (VB2, RRAT2, VC2, VJET2, K2, ECC2; eqs. (11)-(14), (62)-(63)):
  ``speed``, ``soi_ratio`` (r_s,a / r_r), ``circular_speed``, ``exhaust_speed`` (c_r),
  ``tankage_factor`` (k_rt), ``eccentricity`` (e_r).

The values become inputs ``electric.*``, ``launch.*``, ``spiral.*``, ``capture.*`` (SI)
and the structure an :class:`~workbench.case.model.ElectricSpec`.
"""

from __future__ import annotations

import math

from .model import ElectricSpec
from .schema import Key, Section

SECTIONS = ("electric", "launch", "spiral", "capture")
DEFAULT_B, DEFAULT_D = 0.75, 14350.0  # BE, DE (l. 1313)

# --- the declarations (workbench.case.schema): the loader, the form and the reference read them
_V = dict(unit="m/s", low=0.0, strict_low=True, required=True)
ELECTRIC = Section("vehicle.electric", "Electric spacecraft", (
    Key("power", unit="kW", low=0.0, strict_low=True, quantity="electric.power", nbody="POWER",
        doc="initial power: stage 1's thrust input, eq. (7) (instead of flow_rate or thrust_to_weight)"),
    Key("solar", "flag", default=False, nbody="SOLAR",
        doc="solar power, the power ratio of eq. (8) (its 0.13 and 0.652 AU breaks are located events); "
            "else constant (nuclear) power"),
    Key("tankage", unit="1", low=0.0, high=1.0, quantity="vehicle.tankage_factor", nbody="KE",
        doc="tankage factor k_t of eq. (9) (the same as vehicle.tankage_factor)"),
    Key("structure", unit="1", low=0.0, high=1.0, quantity="vehicle.structure_factor", nbody="STRUCT",
        doc="structure factor k_s of eq. (10) (the same as vehicle.structure_factor)"),
    Key("alpha_ps", unit="kg/kW", low=0.0, default=0.0, quantity="electric.alpha_ps", nbody="ALFPOW",
        doc="specific mass of the power system, eq. (3)"),
    Key("efficiency", "section", section="vehicle.electric.efficiency",
        doc="the thruster efficiency of eq. (4), eta = b c^2 / (c^2 + d^2)"),
    Key("jettison", "flag", default=False, nbody="DISPO",
        doc="drop the propulsion system and tankage before the retro (j = 1 of eqs. (11), (71))"),
    Key("reference_mass", unit="kg", low=0.0, strict_low=True, quantity="electric.reference_mass",
        nbody="BOOSTM", doc="m_ref of eq. (15): payload_ratio becomes m_n / m_ref; with power, m0 from eq. (16)"),
), doc="NBODY's electric-spacecraft mass budget, eqs. (1)-(13); the payload ratio becomes m_n/m_ref (15).",
    manual="l. 1294-1357", quantities=("electric.power", "electric.alpha_ps", "electric.efficiency_b",
                                       "electric.efficiency_d", "electric.reference_mass"))
EFFICIENCY = Section("vehicle.electric.efficiency", "Thruster efficiency", (
    Key("b", unit="1", default=DEFAULT_B, low=0.0, strict_low=True, high=1.0, quantity="electric.efficiency_b",
        nbody="BE", doc="the efficiency of a fast jet, eq. (4)"),
    Key("d", unit="m/s", default=DEFAULT_D, low=0.0, quantity="electric.efficiency_d", nbody="DE",
        doc="the exhaust speed of half that efficiency, eq. (4)"),
), manual="l. 1313")


def _hyperbola(name, n, what, body, radius, exhaust):
    """The four keys launch and capture share (VB, RRAT, VC, VJET with NBODY's suffix n)."""
    return (Key("speed", quantity=f"{name}.speed", nbody=f"VB{n}", doc=what, **_V),
            Key("soi_ratio", unit="1", low=1.0, strict_low=True, required=True, quantity=f"{name}.soi_ratio",
                nbody=f"RRAT{n}", doc=f"the {body} body's sphere of influence over the {radius}"),
            Key("circular_speed", quantity=f"{name}.circular_speed", nbody=f"VC{n}",
                doc=f"circular speed at the {radius}", **_V),
            Key("exhaust_speed", quantity=f"{name}.exhaust_speed", nbody=f"VJET{n}", doc=exhaust, **_V))


LAUNCH = Section("vehicle.launch", "Analytic launch", _hyperbola(
    "launch", 1, "launch (burnout) speed v_l, eqs. (15)-(18)", "departure", "launch radius",
    "exhaust speed c_l of the launch vehicle's last stage") + (
    Key("k", unit="1", low=0.0, required=True, quantity="launch.k", nbody="K1",
        doc="k_l of the launch-vehicle curve, eq. (15)"),
), doc="The analytic high-thrust launch, eqs. (15)-(18), (58)-(59) (or vehicle.spiral).", manual="l. 1330-1336",
    quantities=("launch.*",), template="{speed: 13375 m/s, soi_ratio: 150, "  # Example 2's
                                      "circular_speed: 7810 m/s, exhaust_speed: 3811 m/s, k: 0.129}")
SPIRAL = Section("vehicle.spiral", "Escape spiral", (
    Key("circular_speed", quantity="spiral.circular_speed", nbody="VC1",
        doc="circular speed of the orbit the spiral starts from, eqs. (19), (20), (55)", **_V),
), doc="The analytic low-thrust escape spiral (SPIR), instead of vehicle.launch.", manual="l. 1335",
    quantities=("spiral.circular_speed",), template="{circular_speed: 7795 m/s}")
CAPTURE = Section("vehicle.capture", "Analytic capture", _hyperbola(
    "capture", 2, "retro speed v_r, eqs. (11)-(14)", "arrival", "capture radius",
    "exhaust speed c_r of the retro") + (
    Key("tankage_factor", unit="1", low=0.0, default=0.0, quantity="capture.tankage_factor", nbody="K2",
        doc="retro tankage factor k_rt"),
    Key("eccentricity", unit="1", low=0.0, high=1.0, default=0.0, quantity="capture.eccentricity", nbody="ECC2",
        doc="eccentricity e_r of the capture orbit"),
), doc="The analytic high-thrust capture, eqs. (11)-(14), (62)-(63): v, gamma at arrival are eq. (62)'s.",
    manual="l. 1337-1345", quantities=("capture.*",),
    template="{speed: 43200 m/s, soi_ratio: 345, circular_speed: 30500 m/s, exhaust_speed: 2940 m/s}")
SECTION_DECLS = (ELECTRIC, EFFICIENCY, LAUNCH, SPIRAL, CAPTURE)


def _fields(section):
    """(key, unit, low, strictly above low, high, required, default) rows of a declaration."""
    return tuple((k.name, k.unit, k.low, k.strict_low, k.high, k.required, k.default) for k in section.keys)


ELECTRIC_KEYS = ELECTRIC.names()
LAUNCH_FIELDS, SPIRAL_FIELDS, CAPTURE_FIELDS = _fields(LAUNCH), _fields(SPIRAL), _fields(CAPTURE)

#: level1.optimize keys (OPTC, OPTA, OPTVB1, OPTVB2) in NBODY's order (Example 3, l. 2311-2317)
OPTIMIZE_ORDER = ("isp", "flow_rate", "launch_speed", "retro_speed")
OPTIMIZE_NBODY = {"isp": "OPTC", "flow_rate": "OPTA", "launch_speed": "OPTVB1", "retro_speed": "OPTVB2"}


def optimize_pair(key: str, thrust_input: str) -> tuple[str, str]:
    """(unknown, condition) quantity names that ``level1.optimize: [key]`` appends (l. 1507-1512).

    ``flow_rate`` (OPTA) varies stage 1's thrust input: the flow rate, the thrust-to-weight
    ratio (as in Example 3) or the initial power."""
    if key == "isp":
        return "stage[1].isp", "transversality.isp"
    if key == "flow_rate":
        unknown = "electric.power" if thrust_input == "power" else f"stage[1].{thrust_input}"
        return unknown, "transversality.flow_rate"
    if key == "launch_speed":
        return "launch.speed", "transversality.launch_speed"
    return "capture.speed", "transversality.retro_speed"


def sections(ctx, vehicle, inputs) -> ElectricSpec | None:
    """Read the four sections; None when the case has none of them."""
    if not any(k in vehicle for k in SECTIONS):
        return None
    el = ctx.mapping(vehicle, "electric", "vehicle.electric")
    ctx.known(el, ELECTRIC.names(), "vehicle.electric")
    for key, qname in (("tankage", "tankage_factor"), ("structure", "structure_factor")):
        if key in el and qname in vehicle:
            ctx.fail(el, key, f"vehicle.electric.{key}", f"give vehicle.{qname} or vehicle.electric.{key} "
                     f"(the same {'KE' if key == 'tankage' else 'STRUCT'}), not both")
        value = ctx.key(ELECTRIC.key(key), el, f"vehicle.electric.{key}")
        if value is not None:
            inputs[f"vehicle.{qname}"] = value
    inputs["electric.alpha_ps"] = ctx.key(ELECTRIC.key("alpha_ps"), el, "vehicle.electric.alpha_ps")
    eff = ctx.mapping(el, "efficiency", "vehicle.electric.efficiency")
    ctx.known(eff, EFFICIENCY.names(), "vehicle.electric.efficiency")
    b = ctx.number(eff, "b", "vehicle.electric.efficiency.b", "1", default=DEFAULT_B)
    if not 0.0 < b <= 1.0:
        ctx.fail(eff, "b", "vehicle.electric.efficiency.b",
                 f"expected a value in (0, 1]: eq. (4), eta = b c^2/(c^2 + d^2), approaches b for a fast jet "
                 f"and an efficiency above 1 (or <= 0) is not physical, got {eff['b']!r}")
    inputs["electric.efficiency_b"] = b
    inputs["electric.efficiency_d"] = ctx.key(EFFICIENCY.key("d"), eff, "vehicle.electric.efficiency.d")
    m_ref = ctx.key(ELECTRIC.key("reference_mass"), el, "vehicle.electric.reference_mass")
    if m_ref is not None:
        inputs["electric.reference_mass"] = m_ref
    power = ctx.key(ELECTRIC.key("power"), el, "vehicle.electric.power")
    launch = _launch(ctx, vehicle, inputs)
    spiral = _spiral(ctx, vehicle, inputs)
    capture = _capture(ctx, vehicle, inputs)
    if launch and spiral:
        ctx.fail(vehicle, "spiral", "vehicle.spiral", "give vehicle.launch (high-thrust launch) or "
                 "vehicle.spiral (low-thrust escape spiral), not both: they are two departure options (l. 282)")
    if power is not None:
        inputs["electric.power"] = power
        if spiral:
            ctx.fail(el, "power", "vehicle.electric.power", "the escape spiral is not allowed with the power "
                     "input: give stage 1 a flow_rate or thrust_to_weight instead (l. 296, 1335)")
        if not launch or m_ref is None:
            ctx.fail(el, "power", "vehicle.electric.power", "the power input needs the analytic launch "
                     "(vehicle.launch) and vehicle.electric.reference_mass (BOOSTM): the initial mass comes "
                     "from the launch-vehicle curve, eq. (16) (l. 1319)")
    return ElectricSpec(solar=ctx.key(ELECTRIC.key("solar"), el, "vehicle.electric.solar"),
                        jettison=ctx.key(ELECTRIC.key("jettison"), el, "vehicle.electric.jettison"),
                        power_input=power is not None, launch=launch, spiral=spiral, capture=capture)


def _soi(ctx, sec, path, key, v, v_c, rrat, eq):
    """v^2 >= 2 v_c^2 (1 - 1/RRAT): the speed must reach the sphere of influence."""
    need = math.sqrt(2.0 * v_c * v_c * (1.0 - 1.0 / rrat))
    if v < need:
        ctx.fail(sec, key, f"{path}.{key}", f"expected a value >= {need:.6g} m/s, the speed that reaches the "
                 f"sphere of influence with circular_speed {v_c:g} m/s and soi_ratio {rrat:g} (eq. ({eq})), "
                 f"got {sec[key]!r}")


def _section(ctx, vehicle, decl, inputs):
    """Read ``vehicle.<name>`` by its declaration; (mapping, path, values) or None if absent."""
    if decl.name not in vehicle:
        return None
    sec, values = ctx.section(decl, vehicle, inputs, required=True)
    return sec, decl.path, values


def _launch(ctx, vehicle, inputs) -> bool:
    read = _section(ctx, vehicle, LAUNCH, inputs)
    if read is None:
        return False
    sec, path, v = read
    _soi(ctx, sec, path, "speed", v["speed"], v["circular_speed"], v["soi_ratio"], 59)
    return True


def _spiral(ctx, vehicle, inputs) -> bool:
    return _section(ctx, vehicle, SPIRAL, inputs) is not None


def _capture(ctx, vehicle, inputs) -> bool:
    read = _section(ctx, vehicle, CAPTURE, inputs)
    if read is None:
        return False
    sec, path, v = read
    _soi(ctx, sec, path, "speed", v["speed"], v["circular_speed"], v["soi_ratio"], 63)
    v_min = v["circular_speed"] * math.sqrt(1.0 + v["eccentricity"])
    if v["speed"] < v_min:
        ctx.fail(sec, "speed", f"{path}.speed", f"expected a value >= {v_min:.6g} m/s = circular_speed "
                 f"sqrt(1 + eccentricity): the retro brakes into the capture orbit (eq. (14)), got {sec['speed']!r}")
    return True


def thrust_inputs(ctx, st, sp, i, spec) -> list[str]:
    """The thrust inputs of stage i: at most one of thrust_to_weight, flow_rate, and for
    stage 1 the power of ``vehicle.electric`` (NBODY l. 1304)."""
    given = [k for k in ("thrust_to_weight", "flow_rate") if k in st]
    if i == 1 and spec is not None and spec.power_input:
        if given:
            ctx.fail(st, given[0], f"{sp}.{given[0]}", "enter only one of flow_rate, thrust_to_weight, "
                     "power (vehicle.electric.power is stage 1's thrust input; NBODY l. 1304)")
        if "mass" in st:
            ctx.fail(st, "mass", f"{sp}.mass", "with vehicle.electric.power the initial mass comes from the "
                     "launch-vehicle curve, eq. (16): give vehicle.electric.reference_mass (BOOSTM) instead "
                     "of the mass (VMASS; l. 1319)")
        return ["power"]
    if len(given) > 1:
        ctx.fail(st, given[1], f"{sp}.{given[1]}",
                 "enter only one of thrust_to_weight, flow_rate, power (NBODY l. 1304)")
    return given
