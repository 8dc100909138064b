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

SECTIONS = ("electric", "launch", "spiral", "capture")
ELECTRIC_KEYS = ("power", "solar", "tankage", "structure", "alpha_ps", "efficiency", "jettison",
                 "reference_mass")
# fields of the departure and capture sections: (key, unit, low, strictly above low, high,
# required, default); the values become inputs "<section>.<key>" (SI)
_SPEED = ("m/s", 0.0, True, None, True, None)
LAUNCH_FIELDS = (("speed",) + _SPEED, ("soi_ratio", "1", 1.0, True, None, True, None),
                 ("circular_speed",) + _SPEED, ("exhaust_speed",) + _SPEED,
                 ("k", "1", 0.0, False, None, True, None))
SPIRAL_FIELDS = (("circular_speed",) + _SPEED,)
CAPTURE_FIELDS = (("speed",) + _SPEED, ("soi_ratio", "1", 1.0, True, None, True, None),
                  ("circular_speed",) + _SPEED, ("exhaust_speed",) + _SPEED,
                  ("tankage_factor", "1", 0.0, False, None, False, 0.0),
                  ("eccentricity", "1", 0.0, False, 1.0, False, 0.0))
DEFAULT_B, DEFAULT_D = 0.75, 14350.0  # BE, DE (l. 1313)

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
    ctx.known(el, ELECTRIC_KEYS, "vehicle.electric")
    for key, qname in (("tankage", "tankage_factor"), ("structure", "structure_factor")):
        if key in el and qname in vehicle:
            ctx.fail(el, key, f"vehicle.electric.{key}", f"give vehicle.{qname} or vehicle.electric.{key} "
                     f"(the same {'KE' if key == 'tankage' else 'STRUCT'}), not both")
        value = ctx.number(el, key, f"vehicle.electric.{key}", "1", low=0.0, high=1.0)
        if value is not None:
            inputs[f"vehicle.{qname}"] = value
    inputs["electric.alpha_ps"] = ctx.number(el, "alpha_ps", "vehicle.electric.alpha_ps", "kg/kW", low=0.0,
                                             default=0.0)
    eff = ctx.mapping(el, "efficiency", "vehicle.electric.efficiency")
    ctx.known(eff, ("b", "d"), "vehicle.electric.efficiency")
    b = ctx.number(eff, "b", "vehicle.electric.efficiency.b", "1", default=DEFAULT_B)
    if not 0.0 < b <= 1.0:
        ctx.fail(eff, "b", "vehicle.electric.efficiency.b",
                 f"expected a value in (0, 1]: eq. (4), eta = b c^2/(c^2 + d^2), approaches b for a fast jet "
                 f"and an efficiency above 1 (or <= 0) is not physical, got {eff['b']!r}")
    inputs["electric.efficiency_b"] = b
    inputs["electric.efficiency_d"] = ctx.number(eff, "d", "vehicle.electric.efficiency.d", "m/s", low=0.0,
                                                 default=DEFAULT_D)
    m_ref = ctx.number(el, "reference_mass", "vehicle.electric.reference_mass", "kg", low=0.0, strict_low=True)
    if m_ref is not None:
        inputs["electric.reference_mass"] = m_ref
    power = ctx.number(el, "power", "vehicle.electric.power", "kW", low=0.0, strict_low=True)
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
    return ElectricSpec(solar=ctx.flag(el, "solar", "vehicle.electric.solar", False),
                        jettison=ctx.flag(el, "jettison", "vehicle.electric.jettison", False),
                        power_input=power is not None, launch=launch, spiral=spiral, capture=capture)


def _soi(ctx, sec, path, key, v, v_c, rrat, eq):
    """v^2 >= 2 v_c^2 (1 - 1/RRAT): the speed must reach the sphere of influence."""
    need = math.sqrt(2.0 * v_c * v_c * (1.0 - 1.0 / rrat))
    if v < need:
        ctx.fail(sec, key, f"{path}.{key}", f"expected a value >= {need:.6g} m/s, the speed that reaches the "
                 f"sphere of influence with circular_speed {v_c:g} m/s and soi_ratio {rrat:g} (eq. ({eq})), "
                 f"got {sec[key]!r}")


def _section(ctx, vehicle, name, fields, inputs):
    """Read ``vehicle.<name>`` by its field table; (mapping, path, values) or None if absent."""
    if name not in vehicle:
        return None
    path = f"vehicle.{name}"
    sec = ctx.mapping(vehicle, name, path, required=True)
    ctx.known(sec, tuple(f[0] for f in fields), path)
    values = {key: ctx.number(sec, key, f"{path}.{key}", unit, low=low, strict_low=strict, high=high,
                              required=required, default=default)
              for key, unit, low, strict, high, required, default in fields}
    inputs.update({f"{name}.{key}": value for key, value in values.items()})
    return sec, path, values


def _launch(ctx, vehicle, inputs) -> bool:
    read = _section(ctx, vehicle, "launch", LAUNCH_FIELDS, inputs)
    if read is None:
        return False
    sec, path, v = read
    _soi(ctx, sec, path, "speed", v["speed"], v["circular_speed"], v["soi_ratio"], 59)
    return True


def _spiral(ctx, vehicle, inputs) -> bool:
    return _section(ctx, vehicle, "spiral", SPIRAL_FIELDS, inputs) is not None


def _capture(ctx, vehicle, inputs) -> bool:
    read = _section(ctx, vehicle, "capture", CAPTURE_FIELDS, inputs)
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
