"""Case-file sections of launch vehicles: Earth-fixed start, Mach tables, stage extras.

Called by :mod:`workbench.case.loader` with its error context, so that every message
names the file, line, key path, the bad value and what is allowed:

* ``initial_state.earth_fixed`` (NBODY's MODEI = 4 inputs LAT, LONG, ALT0, VEL0, ELEV,
  AZI, TKICK; l. 1385-1400) -> inputs ``earth_fixed.*`` (SI);
* ``vehicle.aerodynamics`` (CD0C, CDIC, CLC; l. 1325-1327) -> three flat tuples in the
  NBODY word order ``M_1, a, b, c, M_2, ..., M_(n+1)``;
* per stage ``reference_area`` (REFA), ``exit_area`` (AEXIT), ``mass_drop`` (a negative
  VMASS), ``engine_specific_weight``; per vehicle ``tankage_factor`` (KE) and
  ``structure_factor`` (STRUCT).
"""

from __future__ import annotations

import math

from ..units import UnitError, parse_value

EARTH_FIXED_KEYS = ("latitude", "longitude", "altitude", "speed", "elevation", "azimuth",
                    "vertical_rise")
TABLES = (("drag0", "CD0C, eq. (24): C_D0 = a1 + a2 M + a3 M^2"),
          ("drag_induced", "CDIC, eq. (25): C_DI / C_L^2 = a4 + a5 M + a6 M^2"),
          ("lift", "CLC, eq. (26): C_L / sin(alpha) = a7 + a8 M + a9 M^2"))
MAX_INTERVALS = 12  # 49 words of COMMON per table (Table III, 1308-1356)
_FORMAT = "M_1, a, b, c, M_2, a, b, c, ..., M_n (l. 1325)"


def earth_fixed(ctx, init, dims, central_body, inputs) -> None:
    """``initial_state.earth_fixed`` -> ``inputs['earth_fixed.*']`` (SI)."""
    path = "initial_state.earth_fixed"
    ef = ctx.mapping(init, "earth_fixed", path)
    ctx.known(ef, EARTH_FIXED_KEYS, path)
    if central_body != "earth":
        ctx.fail(init, "earth_fixed", path, f"an Earth-fixed start needs the Earth as central body "
                 f"(model.forces: point-mass body: earth), got {central_body!r}")
    units = {"latitude": "deg", "longitude": "deg", "altitude": "m", "speed": "m/s",
             "elevation": "deg", "azimuth": "deg", "vertical_rise": "s"}
    for key in EARTH_FIXED_KEYS:
        low = 0.0 if key in ("speed", "vertical_rise") else None
        default = {"latitude": None, "longitude": None, "altitude": 0.0, "speed": 0.0,
                   "elevation": None, "azimuth": None, "vertical_rise": 0.0}[key]
        value = ctx.number(ef, key, f"{path}.{key}", units[key], low=low, required=default is None,
                           default=default)
        inputs[f"earth_fixed.{key}"] = value
    lat, elev = inputs["earth_fixed.latitude"], inputs["earth_fixed.elevation"]
    for key, value, limit in (("latitude", lat, 90), ("elevation", elev, 90)):
        if abs(value) > math.radians(limit) * (1 + 1e-15):
            ctx.fail(ef, key, f"{path}.{key}",
                     f"expected a value between -{limit} and {limit} deg, got {ef[key]!r}")
    if inputs["earth_fixed.altitude"] < -5000.0:
        ctx.fail(ef, "altitude", f"{path}.altitude",
                 f"expected a value >= -5000 m (the 1962 atmosphere's floor), got {ef['altitude']!r}")
    if dims == 2:
        azi = math.degrees(inputs["earth_fixed.azimuth"]) % 360.0
        if lat != 0.0 or min(abs(azi - 90.0), abs(azi - 270.0)) > 1e-9:
            bad = "latitude" if lat != 0.0 else "azimuth"
            ctx.fail(ef, bad, f"{path}.{bad}", "a 2-dimensional case keeps z = 0: an equatorial site "
                     f"(latitude 0) and an east or west launch (azimuth 90 or 270 deg), got {ef[bad]!r}")
    if inputs["earth_fixed.speed"] == 0.0 and inputs["earth_fixed.vertical_rise"] == 0.0:
        ctx.fail(ef, "vertical_rise" if "vertical_rise" in ef else None, f"{path}.vertical_rise",
                 "a start from rest (speed 0) needs a vertical rise > 0 s: the thrust direction refers "
                 "to the relative velocity (TKICK, l. 1107-1113)")


def mach_tables(ctx, vehicle) -> tuple[tuple[float, ...], ...]:
    """``vehicle.aerodynamics`` -> (CD0C, CDIC, CLC) as flat tuples (empty: no table).

    Each table is NBODY's word list, flat or as rows ``[M_i, a, b, c]`` closed by ``[M_n]``.
    """
    path = "vehicle.aerodynamics"
    aero = ctx.mapping(vehicle, "aerodynamics", path)
    ctx.known(aero, tuple(k for k, _ in TABLES), path)
    out = []
    for key, what in TABLES:
        raw = aero.get(key)
        if raw is None:
            out.append(())
            continue
        tp = f"{path}.{key}"
        if not isinstance(raw, list) or not raw:
            ctx.fail(aero, key, tp, f"expected a Mach table {_FORMAT} ({what}), got {raw!r}")
        words, where = [], []
        for i, item in enumerate(raw):
            row = item if isinstance(item, list) else [item]
            for j in range(len(row)):
                words.append(_word(ctx, row, j, raw, i, tp, len(words)))
                where.append((row, j) if isinstance(item, list) else (raw, i))
        n = (len(words) - 1) // 4
        if len(words) < 5 or (len(words) - 1) % 4:
            ctx.fail(aero, key, tp, f"expected 4 n + 1 numbers, {_FORMAT}, got {len(words)}")
        if n > MAX_INTERVALS:
            ctx.fail(aero, key, tp, f"at most {MAX_INTERVALS} Mach intervals (49 words, Table III), got {n}")
        machs = words[0::4]
        for k, m in enumerate(machs):
            cont, idx = where[4 * k]
            label = f"{tp}[{4 * k + 1}]"
            if m < 0.0:
                ctx.fail(cont, idx, label, f"expected a Mach number >= 0, got {m:g}")
            if k and m <= machs[k - 1]:
                ctx.fail(cont, idx, label, f"Mach numbers must increase: got {m:g} after {machs[k - 1]:g} "
                         f"({_FORMAT})")
        out.append(tuple(words))
    return tuple(out)


def _word(ctx, row, j, raw, i, path, k):
    try:
        return float(parse_value(row[j], "1"))
    except (UnitError, TypeError, ValueError):
        ctx.fail(row, j, f"{path}[{k + 1}]", f"expected a number, got {row[j]!r}")


def stage_extras(ctx, st, sp, i, inputs) -> str:
    """Areas, specific weight and the mass option of stage i; returns the mass input form."""
    for key, unit in (("reference_area", "m^2"), ("exit_area", "m^2"), ("engine_specific_weight", "1")):
        value = ctx.number(st, key, f"{sp}.{key}", unit, low=0.0)
        if value is not None:
            inputs[f"stage[{i}].{key}"] = value
    if "mass_drop" in st:
        if i == 1:
            ctx.fail(st, "mass_drop", f"{sp}.mass_drop", "the first stage has no stage before it to drop "
                     "mass from: give mass")
        if "mass" in st:
            ctx.fail(st, "mass_drop", f"{sp}.mass_drop", "give mass (VMASS > 0) or mass_drop (VMASS < 0), "
                     "not both")
        inputs[f"stage[{i}].mass_drop"] = ctx.number(st, "mass_drop", f"{sp}.mass_drop", "kg", low=0.0,
                                                     strict_low=True)
        return "drop"
    return "set" if "mass" in st else "continuous"


def vehicle_factors(ctx, vehicle, inputs) -> None:
    """KE and STRUCT (eqs. (9), (10)) -> ``vehicle.tankage_factor``, ``vehicle.structure_factor``."""
    for key in ("tankage_factor", "structure_factor"):
        value = ctx.number(vehicle, key, f"vehicle.{key}", "1", low=0.0, high=1.0)
        if value is not None:
            inputs[f"vehicle.{key}"] = value
