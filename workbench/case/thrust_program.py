"""Case-file keys of NBODY's thrust programs besides the constant angles (l. 1410-1441).

* ``alpha_table`` (ALFCOE, eq. (41); the manual's l. 1416 says "eq. (42)"): a specified
  angle alpha(t) = a10 + a11 t + a12 t^2, piecewise in flight time t (s from departure),
  as NBODY's words ``t_1, a10, a11, a12, t_2, ..., t_(n+1)`` or as rows ``[t_i, a10, a11,
  a12]`` closed by ``[t_(n+1)]``; angles in deg, a11 in deg/s, a12 in deg/s^2; referenced to
  the velocity or to the local horizontal as ``alpha_reference`` says (eq. (44));
* ``fixed_angles`` (ALF, eqs. (50)-(52)): up to 5 fixed thrust angles (deg, same
  reference) for an optimally steered 2-D stage: at each instant the engine points along
  the one with the largest Lambda . T_i, and the changes of that choice are located events.
"""

from __future__ import annotations

from ..units import UnitError, parse_value
from .schema import Key

MAX_INTERVALS = 12  # 49 words of COMMON (1458-1506): t_1, (a10, a11, a12)_1, ..., t_13
MAX_FIXED_ANGLES = 5  # ALF(1..5), l. 1418
_FORMAT = "t_1, a10, a11, a12, t_2, ..., t_n (s, deg, deg/s, deg/s^2; l. 1416)"
#: keys of every stage owned here (the loader's stage declaration adds them)
STAGE_PROGRAM_KEYS = (
    Key("alpha_table", "table", nbody="ALFCOE",
        doc=f"specified angle alpha(t) = a10 + a11 t + a12 t^2, eq. (41), piecewise: {_FORMAT} (steering: specified)"),
    Key("fixed_angles", "list", unit="deg", nbody="ALF",
        doc=f"up to {MAX_FIXED_ANGLES} fixed thrust angles chosen by the primer, eqs. (50)-(52) "
            "(steering: optimal, 2-D)"),
)
STAGE_KEYS = tuple(k.name for k in STAGE_PROGRAM_KEYS)
SECTIONS = ()  # no sections of its own: keys of vehicle.stages[i]
_UNITS = ("s", "deg", "deg/s", "deg/s^2")  # t_i, a10, a11, a12: bare numbers are in these


def stage_program(ctx, st, sp, steering, dims) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(alpha_table in SI, fixed_angles in rad) of one stage; empty tuples when not given."""
    table: tuple[float, ...] = ()
    angles: tuple[float, ...] = ()
    if "alpha_table" in st:
        path = f"{sp}.alpha_table"
        if steering != "specified":
            ctx.fail(st, "alpha_table", path, f"alpha_table is a specified thrust program: it needs "
                     f"steering: specified, got steering {steering!r}")
        if "alpha" in st:
            ctx.fail(st, "alpha", f"{sp}.alpha", "give alpha (constant) or alpha_table (eq. (41)), not both")
        table = _table(ctx, st, path)
    if "fixed_angles" in st:
        path = f"{sp}.fixed_angles"
        raw = st["fixed_angles"]
        if steering != "optimal":
            ctx.fail(st, "fixed_angles", path, f"fixed_angles choose among angles by the primer (eq. (50)): "
                     f"they need steering: optimal, got steering {steering!r}")
        if dims != 2:
            ctx.fail(st, "fixed_angles", path, "fixed_angles (ALF) are for 2-dimensional cases (l. 1441)")
        if not isinstance(raw, list) or not 1 <= len(raw) <= MAX_FIXED_ANGLES:
            ctx.fail(st, "fixed_angles", path, f"expected a list of 1 to {MAX_FIXED_ANGLES} angles (deg), "
                     f"got {raw!r}")
        angles = tuple(ctx.number(raw, i, f"{path}[{i + 1}]", "deg", required=True) for i in range(len(raw)))
    return table, angles


def _table(ctx, st, path) -> tuple[float, ...]:
    raw = st["alpha_table"]
    if not isinstance(raw, list) or not raw:
        ctx.fail(st, "alpha_table", path, f"expected a table {_FORMAT}, got {raw!r}")
    words, where = [], []
    for i, item in enumerate(raw):
        row = item if isinstance(item, list) else [item]
        for j in range(len(row)):
            unit = _UNITS[len(words) % 4]
            try:
                words.append(float(parse_value(row[j], unit)))  # SI (rad for the angle terms)
            except (UnitError, TypeError, ValueError) as exc:
                why = str(exc) if isinstance(exc, UnitError) else f"expected a number, got {row[j]!r}"
                ctx.fail(row if isinstance(item, list) else raw, j if isinstance(item, list) else i,
                         f"{path}[{len(words) + 1}]", f"{why} (a table word in {unit}; {_FORMAT})")
            where.append((row, j) if isinstance(item, list) else (raw, i))
    n = (len(words) - 1) // 4
    if len(words) < 5 or (len(words) - 1) % 4:
        ctx.fail(st, "alpha_table", path, f"expected 4 n + 1 numbers, {_FORMAT}, got {len(words)}")
    if n > MAX_INTERVALS:
        ctx.fail(st, "alpha_table", path, f"at most {MAX_INTERVALS} intervals (49 words, Table III), got {n}")
    times = words[0::4]
    for k in range(1, len(times)):
        if times[k] <= times[k - 1]:
            cont, idx = where[4 * k]
            ctx.fail(cont, idx, f"{path}[{4 * k + 1}]", f"times must increase: got {times[k]:g} s after "
                     f"{times[k - 1]:g} s ({_FORMAT})")
    return tuple(words)
