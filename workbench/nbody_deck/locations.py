"""COMMON locations <-> quantity names, read from the quantity catalogue.

The one source of truth for "which COMMON word is which quantity" is the ``nbody`` field
of :mod:`workbench.quantities` (``"TB(i), 1-10"``, ``"PATH, 479"``, ``"RADIUS 480, RMAG(1)
1255"``): this module parses it once into a location table. A range on a ``stage[1].*``
quantity numbers the stages (TB(2) at 2 is ``stage[2].duration``). Where two quantities
name the same word, the first in the catalogue wins (:data:`SHARED` lists them): 398-407
are the stage masses (a negative VMASS, ``mass_drop``, is the same word), 464 is
``launch.circular_speed`` (VC1 also serves the escape spiral) and 2159 (RMASS) the
trajectory quantity ``mass``, which at the end of a flight is the final mass.

DESIRE (866-875, Table III l. 3444) is no fixed quantity: DESIRE(i) is the target of the
i-th level-1 end condition, ``target.<IB(i)>``, which only the case can say
(:func:`quantity_at` takes the matched quantities for that).

Which kinds each deck variable may address (l. 1489-1544): IA an input (level-1
unknown X), IB and IBB a trajectory or vehicle quantity (Y, the criterion Gamma), IAA and
NSWEEP an input or a level-1 target (Z, the sweep parameter s), LOOKX and LOOKSW a
trajectory quantity (interrupts, l. 1472-1487).
"""

from __future__ import annotations

import re

from .. import quantities as Q
from . import table3

DESIRE = table3.by_name("DESIRE").location  # 866
DESIRE_WORDS = 10
USES = {
    "IA": ("input",),
    "IB": ("state", "vehicle"),
    "IBB": ("state", "vehicle"),
    "IAA": ("input", "target"),
    "NSWEEP": ("input", "target"),
    "LOOKX": ("state",),
    "LOOKSW": ("state",),
}
_KIND_TEXT = {"input": "an input", "state": "a trajectory quantity", "vehicle": "a vehicle quantity",
              "target": "a level-1 target (DESIRE, 866-875)"}
# NAME, an optional subscript, an optional "< 0", then a location or a range
_ENTRY = re.compile(r"([A-Z][A-Z0-9]*)(?:\(\w+\))?(?:\s*<\s*0)?,?\s+(\d+)(?:-(\d+))?")
_STAGE = re.compile(r"^stage\[1\]\.(\w+)$")


class LocationError(ValueError):
    """A location that names no quantity this use can take."""


def _build():
    by_location: dict[int, str] = {}
    fortran: dict[int, str] = {}
    shared: dict[int, list[str]] = {}
    for q in Q.all_quantities():
        stage = _STAGE.match(q.name)
        for name, first, last in _ENTRY.findall(q.nbody):
            first = int(first)
            last = int(last) if last else first
            for loc in range(first, last + 1):
                qname = f"stage[{loc - first + 1}].{stage.group(1)}" if stage and last > first else q.name
                if loc in by_location:
                    if by_location[loc] != qname:
                        shared.setdefault(loc, [by_location[loc]]).append(qname)
                    continue
                by_location[loc] = qname
                fortran[loc] = name
    return by_location, fortran, shared


BY_LOCATION, FORTRAN_NAME, SHARED = _build()
_LOCATION_OF = {}
for _loc, _name in sorted(BY_LOCATION.items()):
    _LOCATION_OF.setdefault(_name, _loc)


def location_of(name: str, targets: tuple[str, ...] = ()) -> int | None:
    """The COMMON location of a quantity (the first the catalogue gives), or of a level-1
    target ``target.<q>`` as DESIRE(i) with ``q`` the i-th of ``targets``; None if NBODY
    has none."""
    name = Q.canonical(name)
    if name.startswith(Q.TARGET_PREFIX):
        base = name[len(Q.TARGET_PREFIX):]
        return DESIRE + targets.index(base) if base in targets else None
    return _LOCATION_OF.get(name)


def quantity_at(location: int, use: str, targets: tuple[str, ...] = ()) -> str:
    """The quantity that ``use`` (IA, IB, IAA, IBB, NSWEEP, LOOKX, LOOKSW) addresses at
    ``location``; ``targets`` are the case's level-1 end conditions in IB order (for
    DESIRE). Raises :class:`LocationError` with the reason."""
    kinds = USES[use]
    if DESIRE <= location < DESIRE + DESIRE_WORDS:
        i = location - DESIRE
        if "target" not in kinds:
            raise LocationError(f"location {table3.describe(location)} is a level-1 target, but {use} "
                                f"takes {_kinds(kinds)}")
        if i >= len(targets):
            raise LocationError(f"location {location} is DESIRE({i + 1}), but the case has "
                                f"{len(targets)} level-1 end condition(s) (IB)")
        return Q.TARGET_PREFIX + targets[i]
    name = BY_LOCATION.get(location)
    if name is None:
        raise LocationError(f"location {table3.describe(location)} names no supported quantity; {use} "
                            f"takes {_kinds(kinds)} (`workbench quantities` lists them with their COMMON "
                            f"locations)")
    kind = Q.get(name).kind
    if kind not in kinds:
        raise LocationError(f"location {location} ({FORTRAN_NAME[location]}) is {name!r}, "
                            f"{_KIND_TEXT[kind]}, but {use} takes {_kinds(kinds)}")
    return name


def _kinds(kinds) -> str:
    return " or ".join(_KIND_TEXT[k] for k in kinds)
