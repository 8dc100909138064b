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
from .schema import Key, Section

# --- the declarations (workbench.case.schema) ------------------------------------------
EARTH_FIXED = Section("initial_state.earth_fixed", "Earth-fixed start", (
    Key("latitude", unit="deg", required=True, quantity="earth_fixed.latitude", nbody="LAT",
        doc="geodetic latitude of the site, -90 to 90 deg (0 in a 2-D case)"),
    Key("longitude", unit="deg", required=True, quantity="earth_fixed.longitude", nbody="LONG",
        doc="longitude of the site"),
    Key("altitude", unit="m", default=0.0, quantity="earth_fixed.altitude", nbody="ALT0",
        doc="altitude of the site above the reference ellipsoid, >= -5000 m (the 1962 atmosphere's floor)"),
    Key("speed", unit="m/s", low=0.0, default=0.0, quantity="earth_fixed.speed", nbody="VEL0",
        doc="speed relative to the rotating Earth"),
    Key("elevation", unit="deg", required=True, quantity="earth_fixed.elevation", nbody="ELEV",
        doc="flight-path elevation above the local horizontal, -90 to 90 deg"),
    Key("azimuth", unit="deg", required=True, quantity="earth_fixed.azimuth", nbody="AZI",
        doc="azimuth from north (90 or 270 deg in a 2-D case)"),
    Key("vertical_rise", unit="s", low=0.0, default=0.0, quantity="earth_fixed.vertical_rise", nbody="TKICK",
        doc="duration of the closed-form vertical rise of eqs. (128)-(131); the flight starts at its end"),
), doc="MODEI = 4: a start on the rotating Earth, eqs. (126)-(127) with the latitude corrections "
       "(132)-(133). The central body must be the Earth.", manual="l. 1385-1400",
    quantities=("earth_fixed.*",),
    template="{latitude: 28.5 deg, longitude: -80.6 deg, altitude: 0 m, speed: 0 m/s, elevation: 90 deg, "
             "azimuth: 90 deg, vertical_rise: 10 s}")
EARTH_FIXED_KEYS = EARTH_FIXED.names()
TABLES = (("drag0", "CD0C, eq. (24): C_D0 = a1 + a2 M + a3 M^2"),
          ("drag_induced", "CDIC, eq. (25): C_DI / C_L^2 = a4 + a5 M + a6 M^2"),
          ("lift", "CLC, eq. (26): C_L / sin(alpha) = a7 + a8 M + a9 M^2"))
MAX_INTERVALS = 12  # 49 words of COMMON per table (Table III, 1308-1356)
_FORMAT = "M_1, a, b, c, M_2, a, b, c, ..., M_n (l. 1325)"
AERODYNAMICS = Section("vehicle.aerodynamics", "Aerodynamic tables",
                       tuple(Key(k, "table", doc=f"{what}; {_FORMAT}, flat or as rows [M_i, a, b, c] "
                                 f"closed by [M_n], at most {MAX_INTERVALS} intervals", nbody=what.split(",")[0])
                             for k, what in TABLES),
                       doc="Mach tables of the drag and lift coefficients for the aerodynamics force.",
                       manual="l. 1325-1327", template="{drag0: [0, 0.3, 0, 0, 10]}")
#: keys of every stage owned here (the loader's stage declaration adds them)
STAGE_EXTRA_KEYS = (
    Key("mass_drop", unit="kg", low=0.0, strict_low=True, quantity="stage[i].mass_drop", nbody="VMASS < 0",
        doc="mass dropped at the start of this stage (not for stage 1; instead of mass)"),
    Key("reference_area", unit="m^2", low=0.0, quantity="stage[i].reference_area", nbody="REFA",
        doc="aerodynamic reference area"),
    Key("exit_area", unit="m^2", low=0.0, quantity="stage[i].exit_area", nbody="AEXIT",
        doc="nozzle exit area: the back-pressure loss p A_e of eqs. (21), (22), (40)"),
    Key("engine_specific_weight", unit="1", low=0.0, quantity="stage[i].engine_specific_weight",
        doc="engine mass per thrust weight f/g, added to k_s (l. 2531-2535)"),
)
#: keys of the vehicle owned here
VEHICLE_FACTOR_KEYS = (
    Key("tankage_factor", unit="1", low=0.0, high=1.0, quantity="vehicle.tankage_factor", nbody="KE",
        doc="tankage factor k_t of eq. (9)"),
    Key("structure_factor", unit="1", low=0.0, high=1.0, quantity="vehicle.structure_factor", nbody="STRUCT",
        doc="structure factor k_s of eq. (10)"),
)
VEHICLE_SECTIONS = (AERODYNAMICS,)


def earth_fixed(ctx, init, dims, central_body, inputs) -> None:
    """``initial_state.earth_fixed`` -> ``inputs['earth_fixed.*']`` (SI)."""
    path = "initial_state.earth_fixed"
    ef = ctx.mapping(init, "earth_fixed", path)
    ctx.known(ef, EARTH_FIXED_KEYS, path)
    if central_body != "earth":
        ctx.fail(init, "earth_fixed", path, f"an Earth-fixed start needs the Earth as central body "
                 f"(model.forces: point-mass body: earth), got {central_body!r}")
    for k in EARTH_FIXED.keys:
        inputs[k.quantity] = ctx.key(k, ef, f"{path}.{k.name}")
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
    ctx.known(aero, AERODYNAMICS.names(), path)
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
    for k in STAGE_EXTRA_KEYS[1:]:
        value = ctx.key(k, st, f"{sp}.{k.name}")
        if value is not None:
            inputs[f"stage[{i}].{k.name}"] = value
    if "mass_drop" in st:
        if i == 1:
            ctx.fail(st, "mass_drop", f"{sp}.mass_drop", "the first stage has no stage before it to drop "
                     "mass from: give mass")
        if "mass" in st:
            ctx.fail(st, "mass_drop", f"{sp}.mass_drop", "give mass (VMASS > 0) or mass_drop (VMASS < 0), "
                     "not both")
        inputs[f"stage[{i}].mass_drop"] = ctx.key(STAGE_EXTRA_KEYS[0], st, f"{sp}.mass_drop")
        return "drop"
    return "set" if "mass" in st else "continuous"


def vehicle_factors(ctx, vehicle, inputs) -> None:
    """KE and STRUCT (eqs. (9), (10)) -> ``vehicle.tankage_factor``, ``vehicle.structure_factor``."""
    for k in VEHICLE_FACTOR_KEYS:
        value = ctx.key(k, vehicle, f"vehicle.{k.name}")
        if value is not None:
            inputs[k.quantity] = value
