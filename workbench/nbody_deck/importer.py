"""NBODY deck -> case YAML (TN D-7543's input section, l. 1265-1544).

:func:`import_deck` reads a deck (:mod:`workbench.nbody_deck.namelist`), checks each value
against :mod:`workbench.nbody_deck.variables`, and writes one case file per case:

* data sets accumulate, as NBODY's NAMELIST read changes only what it names (l. 1190-1194);
  a data set after one with NSWEEP is a point of that manual sweep (fig. 2: only new values
  of s, or of several quantities, become ``sweep.values`` or ``sweep.points``) until a data
  set sets NSWEEP again; every other data set is a case of its own;
* stage arrays (TB, VMASS, ISP, TW, PFLOW, NOPT, REFA, AEXIT, STEP; the number of stages is
  the number of non-zero TB, l. 1317) become ``vehicle.stages``; NOPT(i) = 0 a specified
  (ALFCOE) or ballistic stage, NOPT(i) != 0 an optimally steered one;
* the COMMON locations of IA, IB, IAA, IBB, LOOKX, LOOKSW and NSWEEP become quantity names
  (:mod:`workbench.nbody_deck.locations`), DESIRE(i) the target of the i-th end condition;
* NOPT 1-5 become ``level1.preset`` (Table IV fills vary and match), 6 and 7 ``level1.nopt``
  with IA/IB; OPTA, OPTC, OPTVB1, OPTVB2 ``level1.optimize``; PS != 0 selects the
  alternative costates PS, DPS, KAPPA, DKAPPA, LAM (l. 1439), else LAMDA;
* IAA without SVALUE is level 2 (IBB, TOL2, PERT2); IAA with SVALUE the automatic sweep
  (one IAA) or the multidimensional one (several, eq. (135)).

Values keep the deck's units in the YAML (``4.32e7 s``, ``30 deg``): the loader converts
them exactly as it converts a hand-written case. Variables the deck leaves at NBODY's
default are left out, except where the case format's default differs from NBODY's
(VMASS(1) = 1 kg, ERLIMT = 3e-4 beside a given EREF, DELMAX = 50 days).

Whatever cannot be converted (an unknown variable, a location naming no quantity, a
wrong-typed value, a combination the manual forbids, an option not available yet) is a
:class:`~workbench.nbody_deck.namelist.Problem` ``deck:line: VARIABLE: message``; the rest
of the deck is still converted, and the problems head the case file as comments. The
generated YAML is loaded by the case loader; an error it finds is traced back to the deck
variable that wrote the key, which is then dropped and reported, until the case loads.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from pathlib import Path

from .. import quantities as Q
from ..case.electric import CAPTURE_FIELDS, ELECTRIC_KEYS, LAUNCH_FIELDS, SPIRAL_FIELDS
from ..case.loader import PRESET_DEFAULT_TARGETS, PRESETS, loads_case, preset_fill
from ..case.model import Case
from ..errors import CaseError, read_text
from . import locations as L
from . import namelist, variables
from .namelist import Deck, Problem
from .variables import BY_NAME, VARIABLES
from .yamltext import dump, quantity

PRESET_NAMES = {v: k for k, v in PRESETS.items()}
STAGE_ARRAYS = ("TB", "VMASS", "ISP", "NOPT", "PFLOW", "TW", "REFA", "AEXIT", "STEP")
# OPTA, OPTC, OPTVB1, OPTVB2 (l. 1507-1512) -> level1.optimize, in the input section's order
OPTIMIZE = (("OPTA", "flow_rate"), ("OPTC", "isp"), ("OPTVB1", "launch_speed"), ("OPTVB2", "retro_speed"))
# ENDX (l. 1478-1480) -> the event action
ENDX_ACTIONS = {-1: "end-flight", 0: "continue", 1: "end-stage"}
AERO_TABLES = (("CD0C", "drag0"), ("CDIC", "drag_induced"), ("CLC", "lift"))
# the variables that make the electric-spacecraft model (l. 1294-1357) part of the case
ELECTRIC_TRIGGERS = ("POWER", "BOOSTM", "SOLAR", "ALFPOW", "BE", "DE", "DISPO", "VB1", "VB2", "SPIR")
ERLIMT_NBODY = 3e-4  # l. 1457: NBODY's ERLIMT does not follow EREF (the plugin's default is 3 EREF)
DOUBLE_WORDS = ("R", "V")  # HD block: double precision, two words per element (Table III)


@dataclass
class ImportedCase:
    """One case of a deck: its YAML, the loaded case (None if it does not load) and what of
    its data sets was not converted."""

    name: str
    yaml: str
    case: Case | None
    problems: list[Problem] = field(default_factory=list)
    line: int = 1  # first line of its data sets


@dataclass
class DeckImport:
    file: str
    cases: list[ImportedCase]
    problems: list[Problem]  # all problems of the deck, by line

    def messages(self) -> list[str]:
        return [p.text(self.file) for p in self.problems]


def import_deck(path, registry=None) -> DeckImport:
    """Read and convert an NBODY deck file."""
    return import_text(read_text(path, "deck"), str(path), registry)


def import_text(text: str, file: str = "deck", registry=None) -> DeckImport:
    deck = namelist.read(text, file)
    groups = list(_cases(deck))
    starts = [line for _, _, line, _ in groups]
    cases = []
    for k, (state, points, line, read_problems) in enumerate(groups):
        # a problem of reading belongs to the case whose data sets hold its line
        end = starts[k + 1] if k + 1 < len(starts) else float("inf")
        read_problems += [p for p in deck.problems
                          if (p.line or 0) < end and (k == 0 or (p.line or 0) >= line)]
        conv = _Converter(state, points, deck, registry, read_problems)
        cases.append(conv.run(k, line))
    problems = [p for c in cases for p in c.problems]
    if not cases:
        problems = list(deck.problems) + [Problem(None, "", "no NAMELIST data set in the deck")]
    for c in cases:
        c.yaml = _header(file, c) + c.yaml
    return DeckImport(file, cases, sorted(problems, key=_by_line))


def _by_line(p: Problem):
    return (p.line or 0, p.variable)


# --- values of the deck, element by element -------------------------------------------------
class State:
    """The deck's values as NBODY holds them after the data sets read so far: per variable,
    element index -> (value, line)."""

    def __init__(self, cells=None):
        self.cells: dict[str, dict[int, tuple[object, int]]] = {k: dict(v) for k, v in (cells or {}).items()}

    def copy(self) -> "State":
        return State(self.cells)

    def apply(self, a: namelist.Assignment, problems: list[Problem]) -> list[tuple[int, object]]:
        """Store an assignment; returns the (index, value) pairs stored."""
        var = BY_NAME.get(a.name)
        if var is None:
            problems.append(Problem(a.line, a.name, _unknown(a.name)))
            return []
        stored = []
        last = a.start + len(a.values) - 1
        if last > var.size:
            what = "a single value" if var.size == 1 else f"{var.size} elements"
            problems.append(Problem(a.line, a.name, f"{a.name} is {what} (l. {var.lines}), got "
                                    f"{'element ' + str(last) if a.subscript or var.size > 1 else str(len(a.values)) + ' values'}"))
            return []
        for k, raw in enumerate(a.values):
            if raw is None:
                continue
            index = a.start + k
            label = a.name if var.size == 1 else f"{a.name}({index})"
            try:
                value = _typed(var, raw)
            except ValueError as exc:
                problems.append(Problem(a.line, label, str(exc)))
                continue
            self.cells.setdefault(a.name, {})[index] = (value, a.line)
            stored.append((index, value))
        return stored

    def given(self, name, index=None) -> bool:
        cells = self.cells.get(name, {})
        return bool(cells) if index is None else index in cells

    def get(self, name, index=1):
        cell = self.cells.get(name, {}).get(index)
        return cell[0] if cell else BY_NAME[name].default_at(index)

    def line(self, name, index=None) -> int | None:
        cells = self.cells.get(name, {})
        if index is not None:
            return cells[index][1] if index in cells else None
        return min((c[1] for c in cells.values()), default=None)

    def indices(self, name) -> list[int]:
        return sorted(self.cells.get(name, {}))

    def array(self, name) -> list:
        """Elements 1 .. the last one given (NBODY's defaults in the gaps)."""
        idx = self.indices(name)
        return [self.get(name, i) for i in range(1, (idx[-1] if idx else 0) + 1)]


def _unknown(name: str) -> str:
    if name in variables.OCR_NAMES:
        return (f"unknown variable; {variables.OCR_NAMES[name]} is meant (the manual's OCR prints "
                f"{name}, inventory sec. 0)")
    close = difflib.get_close_matches(name, list(BY_NAME), n=3, cutoff=0.75)
    hint = f"; did you mean {' or '.join(close)}?" if close else ""
    return f"unknown variable (not an input of TN D-7543, l. 1265-1544){hint}"


def _typed(var, raw):
    if var.type == "logical":
        if isinstance(raw, bool):
            return raw
        raise ValueError(f"expected T or F, got {raw!r}")
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise ValueError(f"expected {'an integer' if var.type == 'int' else 'a number'}"
                         f"{_unit_text(var)}, got {raw!r}")
    if var.type == "int":
        if isinstance(raw, float):
            if not raw.is_integer():
                raise ValueError(f"expected an integer, got {raw!r}")
            return int(raw)
        return raw
    return raw


def _unit_text(var) -> str:
    unit = Q.get(var.quantity).unit if var.quantity else var.unit
    return f" ({unit})" if unit and unit != "1" else ""


def _cases(deck: Deck):
    """(state, sweep points, first line, problems of applying its data sets) per case, in the
    deck's order: a data set after one with NSWEEP != 0 is a point of that manual sweep."""
    state = State()
    current = None
    for ds in deck.data_sets:
        sweeping = current is not None and current[0].get("NSWEEP") != 0
        resets = any(a.name == "NSWEEP" for a in ds.assignments)
        if sweeping and not resets:
            current[1].append([(a, state.apply(a, current[3])) for a in ds.assignments])
            continue
        if current is not None:
            yield current
        problems: list[Problem] = []
        for a in ds.assignments:
            state.apply(a, problems)
        current = (state.copy(), [], ds.line, problems)
    if current is not None:
        yield current


# --- the conversion ---------------------------------------------------------------------------
class _Skip(Exception):
    def __init__(self, line, variable, message):
        super().__init__(message)
        self.problem = Problem(line, variable, message)


class _Converter:
    def __init__(self, state: State, points, deck: Deck, registry, read_problems):
        self.s, self.points, self.deck, self.registry = state, points, deck, registry
        self.doc: dict = {}
        self.comments: dict = {}
        self.origin: dict = {}  # key path tuple -> (line, variable) of the deck item that wrote it
        self.problems: list[Problem] = list(read_problems)
        # a value that could not be read is reported once, not again for what follows from it
        self.unreadable = {p.variable for p in read_problems}
        # what the sections read from each other; set by the steps of run()
        self.dims, self.body, self.no_aero, self.electric, self.earth_fixed = 2, "sun", True, False, False
        self.nopt_of: dict[int, int] = {}
        self.has_level1 = self.has_level2 = self.has_sweep = False
        self.skip: set[str] = set()  # variables already reported, left out of simple()
        self.reported: set[tuple] = set()  # key paths left out because their problem is reported
        self.sections: dict = {}  # vehicle sections of the electric model -> present
        self.line0 = 1
        self.targets: tuple[str, ...] = ()
        self.ephem: tuple | None = None  # EPHEM = T: (departure, arrival) planets

    # -- helpers --
    def put(self, path, value, variable="", line=None, comment=None):
        node = self.doc
        for k in path[:-1]:
            node = node.setdefault(k, {}) if isinstance(node, dict) else node[k]
        if isinstance(node, list) and path[-1] == len(node):
            node.append(value)
        else:
            node[path[-1]] = value
        if variable:
            self.origin[tuple(path)] = (line, variable)
        if comment:
            self.comments[tuple(path)] = comment

    def fail(self, line, variable, message):
        if variable not in self.unreadable:
            self.problems.append(Problem(line, variable, message))

    def value(self, name, index=1, unit=None):
        """A deck value as YAML, in the variable's unit (or ``unit``)."""
        var = BY_NAME[name]
        unit = unit or (Q.get(var.quantity).unit if var.quantity else var.unit)
        return quantity(self.s.get(name, index), unit)

    def line(self, name, index=None):
        return self.s.line(name, index)

    def nonzero(self, name, index=1) -> bool:
        return self.s.given(name, index) and self.s.get(name, index) != 0

    def label(self, name, index):
        return name if BY_NAME[name].size == 1 else f"{name}({index})"

    def where(self, name, index=None):
        return self.line(name, index), (name if index is None else self.label(name, index))

    # -- the case --
    def run(self, k, line) -> ImportedCase:
        self.line0 = line
        title = self.deck.title
        name = title[0] if title else Path(self.deck.file).stem
        if k:
            name += f" (case {k + 1})"
        self.doc["schema"] = 1
        self.doc["name"] = name
        if len(title) > 1:
            self.doc["reference"] = title[1]
        self.doc["description"] = f"Imported from the NBODY deck {Path(self.deck.file).name}, data set at line {line}."
        for step in (self.unsupported, self.model, self.vehicle, self.initial_state, self.costates,
                     self.events, self.level1, self.level2_and_sweep, self.output, self.simple):
            try:
                step()
            except _Skip as skip:
                self.fail(skip.problem.line, skip.problem.variable, skip.problem.message)
        self.order()
        text, case = self.load(name)
        return ImportedCase(name, text, case, sorted(set(self.problems), key=_by_line), line)

    def order(self):
        """The keys in the order of the hand-written cases (the loader's own lists)."""
        self.doc = _ordered(self.doc, TOP_KEYS)
        if "model" in self.doc:
            self.doc["model"] = _ordered(self.doc["model"], ("dimensions", "ephemeris", "forces", "formulation"))
        l1 = self.doc.get("level1")
        if isinstance(l1, dict) and "arrival" in l1 and not l1.get("match"):
            l1.pop("match", None)  # every target from the ephemeris
        vehicle = self.doc.get("vehicle")
        if vehicle:
            self.doc["vehicle"] = vehicle = _ordered(vehicle, VEHICLE_KEYS)
            for key, fields in (("electric", ELECTRIC_KEYS), ("launch", [f[0] for f in LAUNCH_FIELDS]),
                                ("spiral", [f[0] for f in SPIRAL_FIELDS]),
                                ("capture", [f[0] for f in CAPTURE_FIELDS])):
                if key in vehicle:
                    vehicle[key] = _ordered(vehicle[key], fields)
            vehicle["stages"] = [_ordered(st, STAGE_KEYS) for st in vehicle.get("stages", [])]

    def unsupported(self):
        for var in VARIABLES:
            if var.unsupported and any(self.s.get(var.name, i) != var.default_at(i) for i in self.s.indices(var.name)):
                self.fail(self.line(var.name), var.name, f"not converted: {var.unsupported}")

    def model(self):
        s = self.s
        dims = s.get("NDEM")
        if dims not in (2, 3):
            self.fail(self.line("NDEM"), "NDEM", f"expected 2 or 3 dimensions (l. 1267), got {dims!r}")
            dims = 2
        self.dims = dims
        body = s.get("NUMBOD", 1)
        if not 1 <= body <= len(variables.BODIES):
            choices = ", ".join(f"{i} {b}" for i, b in enumerate(variables.BODIES, 1))
            self.fail(self.line("NUMBOD", 1), "NUMBOD(1)", f"expected a body index ({choices}), got {body}")
            body = 1
        self.body = variables.BODIES[body - 1]
        forces = [{"use": "point-mass", "body": self.body}]
        origin = [self.where("NUMBOD", 1) if s.given("NUMBOD", 1) else None]
        self.solar_system(forces, origin)
        for var, plugin in (("OBLATE", "oblate-earth"), ("ROTATE", "earth-rotation")):
            if s.get(var):
                if self.body != "earth":
                    self.fail(self.line(var), var, f"{var} = T is for the Earth: needs NUMBOD(1) = 11 "
                              f"(the origin body is {self.body})")
                    continue
                forces.append({"use": plugin})
                origin.append(self.where(var))
        aero = [v for v in ("REFA", "AEXIT", "CD0C", "CDIC", "CLC") if any(x != 0 for x in s.array(v))]
        if aero:
            if self.body != "earth":
                for v in aero:
                    self.fail(self.line(v), v, "aerodynamics need the Earth's atmosphere: NUMBOD(1) = 11 "
                              f"(the origin body is {self.body})")
                self.no_aero = True
            else:
                forces.append({"use": "aerodynamics"})
                origin.append(self.where(aero[0]))
        self.no_aero = not aero or self.body != "earth"
        if dims != 2:
            self.put(("model", "dimensions"), dims, "NDEM", self.line("NDEM"), "NDEM")
        if any(f["use"] in ("oblate-earth", "aerodynamics") for f in forces):
            # NBODY's costate equations leave out the Earth and air terms (l. 462)
            self.put(("model", "adjoints"), "nbody", *(origin[0] or (None, "")),
                     comment="NBODY's reduced adjoints (l. 462)")
        if len(forces) > 1 or self.body != "sun":
            self.put(("model", "forces"), forces, *(origin[0] or (None, "")),
                     comment="NUMBOD, OBLATE, ROTATE; aerodynamics from REFA, AEXIT, CD0C, CDIC, CLC")
            for j, o in enumerate(origin):
                if o:
                    self.origin[("model", "forces", j)] = o

    def solar_system(self, forces, origin):
        """NUMBOD(2..7), EPHEM, DTOFFJ + TOFFT, XMASS, KBODYS (l. 1272-1281, 1359-1364, 1402-1408):
        perturbing bodies become the n-body force (with NBODY's origin shifts), EPHEM's
        departure and arrival planets the ephemeris start and targets, on NBODY's analytic
        ephemeris (nbody-table1, mean ecliptic and equinox of date)."""
        s = self.s
        listed = []
        for i in s.indices("NUMBOD"):
            b = s.get("NUMBOD", i)
            if i > 1 and b != 0:
                if not 1 <= b <= len(variables.BODIES):
                    self.fail(self.line("NUMBOD", i), f"NUMBOD({i})", f"expected a body index 1-{len(variables.BODIES)}"
                              f", got {b}")
                else:
                    listed.append((variables.BODIES[b - 1], i))
        self.ephem = None
        if s.get("EPHEM"):
            if self.body != "sun" or not 1 <= len(listed) <= 2:
                self.fail(self.line("EPHEM"), "EPHEM", "EPHEM = T needs NUMBOD = 1, departure planet, arrival planet "
                          "(a Sun-centred two-body problem, l. 1406-1407)")
            else:
                self.ephem = (listed[0][0], listed[1][0] if len(listed) > 1 else None)
        elif listed:
            names = [b for b, _ in listed]
            if self.body in names:
                self.fail(self.line("NUMBOD"), "NUMBOD", f"the origin body {self.body} is also a perturbing body")
                names = [b for b in names if b != self.body]
            force = {"use": "n-body", "bodies": names, "xmass": float(s.get("XMASS")), "origin_shifts": True}
            forces.append(force)
            origin.append(self.where("NUMBOD", listed[0][1]))
            kb = s.get("KBODYS")
            note = "NUMBOD(2..7), XMASS; NBODY shifts the origin at the spheres of influence (l. 981)"
            if s.given("KBODYS") and kb < 1 + len(names):
                note += f"; KBODYS = {kb}: NBODY's adjoints kept {kb} bodies, here every body is in them"
            self.comments[("model", "forces", len(forces) - 1)] = note
        for var in ("XMASS", "KBODYS"):
            if s.given(var) and (self.ephem or not listed):
                self.fail(self.line(var), var, "used only with perturbing bodies after the origin in NUMBOD "
                          "(n-body problems, l. 1272-1281)")
        if self.ephem or (listed and not s.get("EPHEM")):
            jd, frac = s.get("DTOFFJ"), s.get("TOFFT")
            line = self.line("DTOFFJ") or self.line("TOFFT") or self.line("NUMBOD")
            self.put(("epoch",), {"julian_day": float(jd), "fraction": float(frac)}, "DTOFFJ", line,
                     "DTOFFJ + TOFFT (Greenwich time, l. 1361, read as TDB)")
            self.put(("model", "ephemeris"), {"use": "nbody-table1", "frame": "of-date"},
                     "EPHEM" if self.ephem else "NUMBOD", line, "NBODY's analytic ephemeris (l. 160-185)")
        else:
            for var in ("DTOFFJ", "TOFFT"):
                if s.given(var) and s.get(var) != BY_NAME[var].default:
                    self.fail(self.line(var), var, "used only with the ephemeris: EPHEM = T or perturbing bodies in "
                              "NUMBOD (l. 1359-1361)")

    # -- vehicle --
    def vehicle(self):
        s = self.s
        tb = s.array("TB")
        n = next((i for i, t in enumerate(tb) if t == 0), len(tb))
        if n == 0:
            raise _Skip(self.line("TB"), "TB", "no stage: TB(1), the flight time of stage 1, is required "
                        "(l. 1301)")
        for i in range(n + 1, len(tb) + 1):
            if tb[i - 1] != 0:
                self.fail(self.line("TB", i), f"TB({i})", f"the stages are the non-zero TB from TB(1) on "
                          f"(l. 1317); TB({n + 1}) = 0 ends them")
        for name in STAGE_ARRAYS[1:]:
            for i in s.indices(name):
                if i > n and s.get(name, i) != BY_NAME[name].default_at(i):
                    self.fail(self.line(name, i), f"{name}({i})", f"the deck has {n} stage(s) (non-zero TB)")
        self.n_stages = n
        self.electric = any(s.given(v) and s.get(v) != BY_NAME[v].default for v in ELECTRIC_TRIGGERS)
        self.launch_and_capture_checks()
        stages = []
        self.put(("vehicle", "stages"), stages)
        self.nopt_of = {}
        for i in range(1, n + 1):
            stages.append({})
            try:
                self.stage(i)
            except _Skip as skip:
                self.fail(skip.problem.line, skip.problem.variable, skip.problem.message)
        self.vehicle_factors()
        if self.electric:
            self.electric_sections()
        self.aero_tables()

    def stage(self, i):
        s = self.s
        sp = ("vehicle", "stages", i - 1)
        tb = s.get("TB", i)
        if tb > 0:
            self.put(sp + ("duration",), self.value("TB", i), f"TB({i})", self.line("TB", i), f"TB({i})")
        else:
            self.put(sp + ("end_time",), quantity(-tb, BY_NAME["TB"].unit), f"TB({i})", self.line("TB", i),
                     f"TB({i}) < 0: the time of stages 1 to {i}")
        thrust = [v for v in ("TW", "PFLOW") if self.nonzero(v, i)]
        if i == 1 and self.nonzero("POWER"):
            thrust.append("POWER")
        for extra in thrust[1:]:
            idx = None if extra == "POWER" else i
            self.fail(self.line(extra, idx), extra if idx is None else f"{extra}({i})",
                      f"enter only one of PFLOW, TW, POWER (l. 1304-1307); {thrust[0]}"
                      f"{'' if thrust[0] == 'POWER' else f'({i})'} is given")
        form = thrust[0] if thrust else None
        if form == "TW":
            self.put(sp + ("thrust_to_weight",), self.value("TW", i), f"TW({i})", self.line("TW", i), f"TW({i})")
        elif form == "PFLOW":
            self.put(sp + ("flow_rate",), self.value("PFLOW", i), f"PFLOW({i})", self.line("PFLOW", i),
                     f"PFLOW({i})")
        vmass = s.get("VMASS", i)
        if i == 1:
            if form == "POWER":
                if s.given("VMASS", 1):
                    self.fail(self.line("VMASS", 1), "VMASS(1)", "with POWER the initial mass comes from the "
                              "launch-vehicle curve, eq. (16): enter BOOSTM, not VMASS (l. 1319)")
            elif vmass <= 0:
                self.fail(self.line("VMASS", 1), "VMASS(1)", f"expected the initial mass > 0 kg, got {vmass!r}")
            else:
                self.put(sp + ("mass",), self.value("VMASS", 1), "VMASS(1)", self.line("VMASS", 1),
                         "VMASS(1)" if s.given("VMASS", 1) else "VMASS(1) default, l. 1296")
        elif vmass > 0:
            self.put(sp + ("mass",), self.value("VMASS", i), f"VMASS({i})", self.line("VMASS", i), f"VMASS({i})")
        elif vmass < 0:
            self.put(sp + ("mass_drop",), quantity(-vmass, BY_NAME["VMASS"].unit), f"VMASS({i})", self.line("VMASS", i),
                     f"VMASS({i}) < 0: mass dropped before stage {i}")
        if form or self.nonzero("ISP", i):
            isp = s.get("ISP", i)
            if form and isp <= 0:
                self.origin[sp + ("isp",)] = (self.line("ISP", i), f"ISP({i})")  # the loader's complaint is this
                self.reported.add(sp + ("isp",))  # reported here: not again when the loader misses it
                self.fail(self.line("ISP", i) or self.line(form, None if form == "POWER" else i), f"ISP({i})",
                          f"a thrusting stage needs ISP({i}) > 0 s (l. 1300), "
                          f"{'got ' + repr(isp) if s.given('ISP', i) else 'none given'}")
            else:
                self.put(sp + ("isp",), self.value("ISP", i), f"ISP({i})", self.line("ISP", i), f"ISP({i})")
        nopt = s.get("NOPT", i)
        if nopt != 0 and not form:
            self.fail(self.line("NOPT", i), f"NOPT({i})", "an optimally steered stage needs thrust: TW, PFLOW "
                      "or POWER (l. 1304)")
            nopt = 0
        if abs(nopt) > 7:
            self.fail(self.line("NOPT", i), f"NOPT({i})", f"expected -7 to 7 (Table IV), got {nopt}")
            nopt = 0
        if nopt:
            self.nopt_of[i] = nopt
            self.put(sp + ("steering",), "optimal", f"NOPT({i})", self.line("NOPT", i), f"NOPT({i}) = {nopt}")
            if s.given("COAST"):
                self.put(sp + ("coast",), s.get("COAST"), "COAST", self.line("COAST"), "COAST")
            if s.given("ALF"):
                if self.dims != 2:
                    self.fail(self.line("ALF"), "ALF", "the fixed thrust angles are for 2-dimensional cases (l. 1441)")
                else:
                    self.put(sp + ("fixed_angles",), [quantity(a, BY_NAME["ALF"].unit) for a in s.array("ALF")], "ALF",
                             self.line("ALF"), "ALF: the primer picks among these, eq. (50)")
                    self.alpha_reference(sp)
        elif form:
            self.put(sp + ("steering",), "specified", f"NOPT({i})", self.line("NOPT", i),
                     f"NOPT({i}) = 0: thrust angles ALFCOE (default alpha = 0)")
            if s.given("ALFCOE"):
                words = s.array("ALFCOE")
                rows = [words[j:j + 4] for j in range(0, len(words), 4)]
                self.put(sp + ("alpha_table",), rows, "ALFCOE", self.line("ALFCOE"),
                         "ALFCOE, eq. (41): t_i s, a10 deg, a11 deg/s, a12 deg/s^2; ..., t_n")
            self.alpha_reference(sp)
        if self.nonzero("BETA"):
            self.put(sp + ("beta",), self.value("BETA"), "BETA", self.line("BETA"), "BETA")
        for name, key in (("STEP", "step"), ("REFA", "reference_area"), ("AEXIT", "exit_area")):
            if self.nonzero(name, i) and not (name != "STEP" and self.no_aero):
                self.put(sp + (key,), self.value(name, i), f"{name}({i})", self.line(name, i), f"{name}({i})")

    def alpha_reference(self, sp):
        if self.s.get("ALPHAC"):
            self.put(sp + ("alpha_reference",), "circumferential", "ALPHAC", self.line("ALPHAC"), "ALPHAC = T")

    def vehicle_factors(self):
        where = ("vehicle", "electric") if self.electric else ("vehicle",)
        for var, plain, electric in (("KE", "tankage_factor", "tankage"), ("STRUCT", "structure_factor", "structure")):
            if self.s.given(var):
                self.put(where + (electric if self.electric else plain,), self.value(var), var,
                         self.line(var), var)
        if self.s.given("ALFCOE") and not any(st.get("steering") == "specified"
                                              for st in self.doc["vehicle"]["stages"]):
            self.fail(self.line("ALFCOE"), "ALFCOE", "the thrust-angle table is for stages with NOPT = 0 and "
                      "thrust; the deck has none")
        if self.s.given("ALF") and not self.nopt_of:
            self.fail(self.line("ALF"), "ALF", "the fixed thrust angles are for stages with NOPT != 0; the deck "
                      "has none")

    def launch_and_capture_checks(self):
        for var in ("RRAT1", "VJET1", "K1"):
            if self.s.given(var) and not self.nonzero("VB1"):
                self.fail(self.line(var), var, "used only with the analytic high-thrust launch, VB1 > 0 "
                          "(l. 1338-1345)")
        if self.s.given("VC1") and not (self.nonzero("VB1") or self.s.get("SPIR")):
            self.fail(self.line("VC1"), "VC1", "used only with the analytic launch (VB1 > 0) or the escape spiral "
                      "(SPIR = T) (l. 1336, 1344)")
        for var in ("RRAT2", "VC2", "VJET2", "K2", "ECC2"):
            if self.s.given(var) and not self.nonzero("VB2"):
                self.fail(self.line(var), var, "used only with the analytic high-thrust capture, VB2 > 0 "
                          "(l. 1347-1357)")

    def electric_sections(self):
        s = self.s
        self.doc["vehicle"].setdefault("electric", {})
        launch = self.nonzero("VB1")
        capture = self.nonzero("VB2")
        spiral = bool(s.get("SPIR"))
        if spiral and launch:
            self.fail(self.line("SPIR"), "SPIR", "give the escape spiral (SPIR) or the high-thrust launch (VB1), "
                      "not both (l. 1331-1345)")
            spiral = False
        if spiral and self.nonzero("POWER"):
            self.fail(self.line("SPIR"), "SPIR", "the spiral escape is not allowed with POWER (l. 296)")
            spiral = False
        self.sections = {("vehicle", "electric"): True, ("vehicle", "launch"): launch,
                         ("vehicle", "capture"): capture}
        if launch or spiral:
            key = ("vehicle", "launch" if launch else "spiral", "circular_speed")
            if s.given("VC1"):  # else the loader asks for it
                self.put(key, self.value("VC1"), "VC1", self.line("VC1"), "VC1")
        if spiral:
            self.doc["vehicle"].setdefault("spiral", {})
            self.origin[("vehicle", "spiral")] = self.where("SPIR")

    def aero_tables(self):
        for var, key in AERO_TABLES:
            if self.s.given(var) and not self.no_aero:
                words = self.s.array(var)
                rows = [words[j:j + 4] for j in range(0, len(words), 4)]
                self.put(("vehicle", "aerodynamics", key), rows, var, self.line(var),
                         f"{var}: M_i, a, b, c; ...; M_n")

    # -- initial state --
    def initial_state(self):
        s = self.s
        mode = s.get("MODEI")
        ef_vars = [v.name for v in VARIABLES if v.key[:2] == ("initial_state", "earth_fixed")]
        el_vars = ("E", "OMEGA", "NODE", "INCL", "MA", "RECTUM")
        if mode not in (2, 4, -1, 1, -2):
            self.fail(self.line("MODEI"), "MODEI", f"expected 2 (rectangular input), -1 (orbit elements), 4 "
                      f"(Earth-fixed), integrated in rectangular coordinates, or 1 (orbit elements) or -2 "
                      f"(rectangular input) integrated as orbit elements (l. 1447-1452), got {mode}")
            mode = 4 if any(s.given(v) for v in ef_vars) else 2
        if mode in (-1, 1) and not s.given("RECTUM"):
            self.fail(self.line("MODEI"), "MODEI", f"MODEI = {mode} takes the orbit elements E, OMEGA, NODE, INCL, "
                      "MA, RECTUM (l. 1375-1383): RECTUM is missing")
            mode = 2 if mode == -1 else -2
        if mode in (1, -2):  # orbit-element integration (eqs. (109)-(114))
            form = {"use": "orbit-elements"}
            if s.given("ETOL"):
                form["e_tol"] = float(s.get("ETOL"))
            self.put(("model", "formulation"), form, "MODEI", self.line("MODEI"), f"MODEI = {mode}")
        elif s.given("ETOL"):
            self.fail(self.line("ETOL"), "ETOL", "used only with orbit-element integration (MODEI = 1, -2)")
        if self.ephem:
            for v in ("R", "V") + el_vars:
                if s.given(v):
                    self.fail(self.line(v), v, "not used with EPHEM = T (the departure planet's state, l. 1402)")
            self.put(("initial_state", "ephemeris"), self.ephem[0], "EPHEM", self.line("EPHEM"),
                     "EPHEM = T: the departure planet NUMBOD(2)")
            return
        if mode in (-1, 1):  # orbit-element input, rad and m (l. 1375-1383)
            keys = ("eccentricity", "argument_of_pericenter", "node", "inclination", "mean_anomaly", "semilatus_rectum")
            el = {}
            for var, key in zip(el_vars, keys):
                v = float(s.get(var))
                el[key] = v if key == "eccentricity" else quantity(v, "m") if key == "semilatus_rectum" \
                    else f"{v!r} rad"
            self.put(("initial_state", "elements"), el, "MODEI", self.line("MODEI"), "E, OMEGA, NODE, INCL, MA, RECTUM")
            return
        for v in el_vars:
            if s.given(v):
                self.fail(self.line(v), v, "used only with orbit-element input (MODEI = -1 or 1, l. 1375-1383)")
        self.earth_fixed = mode == 4
        if mode == 4:
            self.doc.setdefault("initial_state", {}).setdefault("earth_fixed", {})
            if s.given("MODEI"):
                self.origin[("initial_state", "earth_fixed")] = self.where("MODEI")
                self.comments[("initial_state", "earth_fixed")] = "MODEI = 4"
            for v in ("R", "V"):
                if s.given(v):
                    self.fail(self.line(v), v, "not used with MODEI = 4 (the Earth-fixed input LAT, LONG, ALT0, "
                              "VEL0, ELEV, AZI, TKICK gives the start)")
            return
        for v in ef_vars:
            if s.given(v):
                self.fail(self.line(v), v, "used only with MODEI = 4 (Earth-fixed input, l. 1385-1400)")
        if not s.given("R"):
            raise _Skip(self.line0, "R", "missing: the initial position R (and velocity V) of MODEI = 2 (l. 1372)")
        for var, key in (("R", "position"), ("V", "velocity")):
            self.put(("initial_state", key), [self.value(var, i) for i in (1, 2, 3)], var, self.line(var), var)

    # -- costates --
    def costates(self):
        s = self.s
        alt = ("PS", "DPS", "KAPPA", "DKAPPA", "LAM")
        if self.nonzero("PS"):
            for var in ("LAMDA",):
                if s.given(var):
                    self.fail(self.line(var), var, "not used: PS != 0 selects the alternative set PS, DPS, KAPPA, "
                              "DKAPPA, LAM (l. 1433-1439)")
            for var, key in zip(alt, ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0")):
                if s.given(var):
                    self.put(("costates", key), self.value(var), var, self.line(var), var)
            return
        for var in alt[1:]:
            if s.given(var):
                self.fail(self.line(var), var, "not used: the alternative set PS, DPS, KAPPA, DKAPPA, LAM needs "
                          "PS != 0 (l. 1439)")
        if s.given("LAMDA"):
            lam = [s.get("LAMDA", i) for i in range(1, 8)]
            line = self.line("LAMDA")
            self.put(("costates", "lambda_v"), lam[0:3], "LAMDA", line, "LAMDA(1-3), kg s/m")
            self.put(("costates", "lambda_r"), lam[3:6], "LAMDA", line, "LAMDA(4-6), kg/m")
            self.put(("costates", "lambda_m"), lam[6], "LAMDA", line, "LAMDA(7)")

    # -- interrupts --
    def events(self):
        s = self.s
        used = {3: ("the fixed-angle option ALF", s.given("ALF")),
                4: ("the sphere-of-influence search of n-body runs", False),
                5: ("the engine on/off search of coasting optimal stages",
                    bool(self.nopt_of) and s.get("COAST"))}
        for var in ("XLOOK", "ENDX", "LOOKSW", "SWLOOK"):
            for i in s.indices(var):
                if not self.nonzero("LOOKX", i):
                    self.fail(self.line(var, i), f"{var}({i})", f"has no interrupt LOOKX({i}) to go with it")
        for i in s.indices("LOOKX"):
            loc = s.get("LOOKX", i)
            if loc == 0:
                continue
            label = f"LOOKX({i})"
            if i in used and used[i][1]:
                self.fail(self.line("LOOKX", i), label, f"LOOKX({i}) is taken by {used[i][0]} (l. 1476); use "
                          "LOOKX(1) or LOOKX(2)")
                continue
            try:
                q = L.quantity_at(abs(loc), "LOOKX")
            except L.LocationError as exc:
                self.fail(self.line("LOOKX", i), label, str(exc))
                continue
            ev = {"quantity": q, "equals": quantity(s.get("XLOOK", i), Q.get(q).unit)}
            if s.given("ENDX", i):
                endx = s.get("ENDX", i)
                if endx not in ENDX_ACTIONS:
                    self.fail(self.line("ENDX", i), f"ENDX({i})", f"expected -1 (end the flight), 0 (continue) or "
                              f"1 (end the stage) (l. 1478-1480), got {endx}")
                else:
                    ev["action"] = ENDX_ACTIONS[endx]
            if loc < 0:
                ev["once"] = True
            sw = s.get("LOOKSW", i)
            if sw != 0 or self.nonzero("SWLOOK", i):
                try:
                    q2 = L.quantity_at(abs(sw), "LOOKSW") if sw else "time"
                    ev["armed_when"] = {"quantity": q2, "above": quantity(s.get("SWLOOK", i), Q.get(q2).unit)}
                except L.LocationError as exc:
                    self.fail(self.line("LOOKSW", i), f"LOOKSW({i})", str(exc))
            events = self.doc.setdefault("events", [])
            self.put(("events", len(events)), ev, label, self.line("LOOKX", i),
                     f"LOOKX({i}) = {loc}" + (": a minus sign stops after the first" if loc < 0 else ""))

    # -- level 1 --
    def level1(self):
        s = self.s
        nopt, first = 0, None
        nbvp = s.get("NBVP") if s.given("NBVP") else None
        if nbvp is not None and nbvp not in self.nopt_of:
            self.fail(self.line("NBVP"), "NBVP", f"expected a stage with NOPT != 0, where the boundary-value problem "
                      f"starts (l. 1500; NOPT != 0: {', '.join(map(str, self.nopt_of)) or 'none'}), got {nbvp}")
            self.skip.add("NBVP")
            nbvp = None
        if nbvp is not None:
            first, nopt = nbvp, self.nopt_of[nbvp]
        elif self.nopt_of:
            first = min(self.nopt_of)
            nopt = self.nopt_of[first]
        for i, v in self.nopt_of.items():
            if v != nopt:
                self.fail(self.line("NOPT", i), f"NOPT({i})", f"a case has one level-1 option: stage {first} has "
                          f"NOPT = {nopt}, so NOPT({i}) = {v} cannot be expressed")
        optimize = [(var, key) for var, key in OPTIMIZE if s.get(var)]
        self.has_level1 = bool(nopt or s.given("IA") or s.given("IB") or optimize)
        if not self.has_level1:
            return
        if abs(nopt) == 6 and not (s.given("IA") or s.given("IB") or optimize):
            self.has_level1 = False  # an optimally steered flight without a boundary-value problem
            return
        l1 = ("level1",)
        self.doc["level1"] = {}
        nline = self.line("NOPT", first) if first else None
        if nopt in PRESET_NAMES and 1 <= nopt <= 5:
            self.put(l1 + ("preset",), PRESET_NAMES[nopt], f"NOPT({first})", nline, f"NOPT = {nopt}")
        elif nopt:
            self.put(l1 + ("nopt",), nopt, f"NOPT({first})", nline, f"NOPT = {nopt}")
        if nbvp is not None:
            self.put(l1 + ("nbvp",), nbvp, "NBVP", self.line("NBVP"), "NBVP")
        self.origin.setdefault(l1, (nline or self.line("IA") or self.line("IB"), f"NOPT({first})" if first else "IA"))
        _, auto = preset_fill(nopt, self.dims)
        if auto:
            for var in ("IA", "IB"):
                if s.given(var):
                    self.fail(self.line(var), var, f"NOPT {nopt} fills {var} itself (Table IV, l. 653-669); {var} "
                              "is for NOPT 0, 6 and 7")
            targets = auto
        else:
            vary = []
            for i, loc in enumerate(s.array("IA"), 1):
                if loc == 0:
                    continue
                try:
                    vary.append((L.quantity_at(loc, "IA"), i))
                except L.LocationError as exc:
                    self.fail(self.line("IA", i), f"IA({i})", str(exc))
            if vary:
                self.put(l1 + ("vary",), [q for q, _ in vary], "IA", self.line("IA"), "IA")
                for j, (_, i) in enumerate(vary):
                    self.origin[l1 + ("vary", j)] = (self.line("IA", i), f"IA({i})")
            targets = []
            for i, loc in enumerate(s.array("IB"), 1):
                if loc == 0:
                    continue
                try:
                    targets.append(L.quantity_at(loc, "IB"))
                except L.LocationError as exc:
                    self.fail(self.line("IB", i), f"IB({i})", str(exc))
                    targets.append(None)  # keep DESIRE(i) with IB(i)
        self.targets = tuple(t for t in targets if t)
        arrival = set()
        if getattr(self, "ephem", None):  # EPHEM = T: DESIRE is the arrival planet's V and R (l. 1503)
            if abs(nopt) == 1 and self.ephem[1]:
                arrival = set(auto)
                self.put(l1 + ("arrival",), {"body": self.ephem[1], "targets": "both"}, "EPHEM", self.line("EPHEM"),
                         "EPHEM = T: DESIRE from the arrival planet NUMBOD(3) (l. 1503)")
            else:
                self.fail(self.line("EPHEM"), "EPHEM", "EPHEM = T: the arrival planet's DESIRE is converted for NOPT 1 "
                          "(Cartesian rendezvous) with NUMBOD = 1, departure, arrival")
        match = {}
        self.put(l1 + ("match",), match)
        # NBODY's level 1 is its hybrid iterator (the case format's default is trust-region)
        self.put(l1 + ("solver",), {"use": "nbody-hybrid"}, comment="NBODY's iterator: univariate search + damped "
                 "Newton (l. 846-890)")
        n_opt = len(optimize)
        for i in range(1, max(len(targets), len(s.array("DESIRE")), len(s.array("WEIGHT"))) + 1):
            desire, weight = s.get("DESIRE", i), s.get("WEIGHT", i)
            if i > len(targets):
                for var, val in (("DESIRE", desire), ("WEIGHT", weight)):
                    if not s.given(var, i):
                        continue
                    if i > len(targets) + n_opt:
                        self.fail(self.line(var, i), f"{var}({i})", f"has no end condition: the case has "
                                  f"{len(targets)} (IB){f' and {n_opt} transversality condition(s)' if n_opt else ''}")
                    elif val != 0:
                        self.fail(self.line(var, i), f"{var}({i})", f"the transversality condition of "
                                  f"{optimize[i - len(targets) - 1][0]} is met at 0 with weight 1 (eqs. (70a)-(70d), "
                                  f"(94)); got {val}")
                continue
            q = targets[i - 1]
            if q is None:
                continue
            if q in arrival:
                if s.given("DESIRE", i):
                    self.fail(self.line("DESIRE", i), f"DESIRE({i})", "EPHEM = T fills it from the arrival planet "
                              "(l. 1503)")
                continue
            unit = Q.get(q).unit
            if auto and not s.given("DESIRE", i) and q in PRESET_DEFAULT_TARGETS and not s.given("WEIGHT", i):
                continue  # the flyby's default target (l. 667)
            line = self.line("DESIRE", i) or self.line("IB", i) or nline
            value = quantity(desire, unit)
            if weight:
                value = {"target": value, "weight": quantity(weight, unit)}
            self.put(l1 + ("match", q), value, f"DESIRE({i})", line,
                     f"DESIRE({i})" + (f", WEIGHT({i})" if weight else "") + ("" if s.given("DESIRE", i) else
                                                                              " (default 0)"))
        if optimize:
            self.put(l1 + ("optimize",), [key for _, key in optimize], optimize[0][0], self.line(optimize[0][0]),
                     ", ".join(var for var, _ in optimize))
            for j, (var, _) in enumerate(optimize):
                self.origin[l1 + ("optimize", j)] = self.where(var)
            # NBODY differenced the partials whenever a transversality condition was asked for
            self.put(l1 + ("partials",), "finite-difference", optimize[0][0], self.line(optimize[0][0]),
                     "OPTA, OPTC, OPTVB1, OPTVB2: NBODY's finite differences (l. 710)")

    # -- level 2 and sweeps --
    def level2_and_sweep(self):
        s = self.s
        iaa = [(loc, i) for i, loc in enumerate(s.array("IAA"), 1) if loc != 0]
        z = []
        for loc, i in iaa:
            try:
                z.append((L.quantity_at(loc, "IAA", self.targets), i))
            except L.LocationError as exc:
                self.fail(self.line("IAA", i), f"IAA({i})", str(exc))
        nsweep = s.get("NSWEEP")
        svalue = s.array("SVALUE")
        self.has_level2 = self.has_sweep = False
        if svalue and not iaa:
            self.fail(self.line("SVALUE"), "SVALUE", "the automatic sweep needs IAA, the COMMON location(s) of "
                      "the swept quantities (l. 1532)")
        if svalue and iaa:
            if nsweep:
                self.fail(self.line("NSWEEP"), "NSWEEP", "give NSWEEP (manual sweep) or IAA with SVALUE (automatic "
                          "sweep), not both (l. 1528-1539)")
                nsweep = 0
            self.automatic_sweep(z, svalue, len(iaa))
        elif z:
            self.level2(z)
        if nsweep:
            self.manual_sweep(nsweep)
        if s.given("PERT2") and not self.has_level2:
            self.fail(self.line("PERT2"), "PERT2", "used only by level 2 (IAA without SVALUE, l. 1514-1522)")
        if s.given("IBB"):
            try:
                q = L.quantity_at(s.get("IBB"), "IBB")
            except L.LocationError as exc:
                self.fail(self.line("IBB"), "IBB", str(exc))
            else:
                key = ("level2", "objective") if self.has_level2 else ("sweep", "criterion") if self.has_sweep \
                    else None
                if key is None:
                    self.fail(self.line("IBB"), "IBB", "used only by level 2 or a sweep (l. 1519)")
                else:
                    self.put(key, q, "IBB", self.line("IBB"), "IBB")

    def level2(self, z):
        s = self.s
        vary = []
        for q, i in z:
            item = q
            if s.given("PERT2", i):
                item = {"quantity": q, "perturbation": s.get("PERT2", i)}
            vary.append(item)
        self.put(("level2", "vary"), vary, "IAA", self.line("IAA"), "IAA" + (", PERT2" if s.given("PERT2") else ""))
        for j, (_, i) in enumerate(z):
            self.origin[("level2", "vary", j)] = (self.line("IAA", i), f"IAA({i})")
        self.has_level2 = True

    def automatic_sweep(self, z, svalue, n_iaa):
        """IAA with SVALUE. ``z``: the IAA entries that name a quantity, with their
        indices (a bad location is reported already); SVALUE(i) belongs to IAA(i)."""
        if not z:
            return  # every IAA location was bad: no sweep rather than one on the wrong quantity
        self.has_sweep = True
        line = self.line("IAA")
        if n_iaa == 1:
            q = z[0][0]
            unit = Q.get(q).unit
            self.put(("sweep", "scheme"), "automatic", "IAA", line, "IAA with SVALUE: a single quantity")
            self.put(("sweep", "quantity"), q, "IAA(1)", line, "IAA(1)")
            self.put(("sweep", "values"), [quantity(v, unit) for v in svalue], "SVALUE", self.line("SVALUE"),
                     "SVALUE: printed in full; the sweep ends at the last")
            return
        self.put(("sweep", "scheme"), "multidimensional", "IAA", line, "IAA with SVALUE: eq. (135)")
        if len(svalue) != n_iaa:
            self.fail(self.line("SVALUE"), "SVALUE", f"the multidimensional sweep needs one sought value per IAA "
                      f"({n_iaa}), got {len(svalue)} (l. 1538-1539)")
        for q, i in z:
            if i <= len(svalue):
                self.put(("sweep", "to", q), quantity(svalue[i - 1], Q.get(q).unit), f"SVALUE({i})",
                         self.line("SVALUE", i), f"IAA({i}), SVALUE({i})")

    def manual_sweep(self, nsweep):
        try:
            q = L.quantity_at(nsweep, "NSWEEP", self.targets)
        except L.LocationError as exc:
            self.fail(self.line("NSWEEP"), "NSWEEP", str(exc))
            return
        points = []
        for assignments in self.points:
            row = {}
            for a, stored in assignments:
                var = BY_NAME.get(a.name)
                if var is None or var.location is None:
                    continue  # unknown names are reported by the reader
                for index, value in stored:
                    stride = 2 if a.name in DOUBLE_WORDS else 1
                    label = a.name if var.size == 1 else f"{a.name}({index})"
                    try:
                        pq = L.quantity_at(var.location + (index - 1) * stride, "NSWEEP", self.targets)
                    except L.LocationError as exc:
                        self.fail(a.line, label, "a later data set of a manual sweep may set only inputs and "
                                  f"level-1 targets (l. 1190-1196): {exc}")
                        continue
                    row[pq] = (quantity(value, Q.get(pq).unit), a.line, label)
            if row:
                points.append(row)
        if not points:
            self.fail(self.line("NSWEEP"), "NSWEEP", "the manual sweep has no later data set with a new value of "
                      "the sweep parameter (fig. 2)")
            return
        self.has_sweep = True
        self.put(("sweep", "scheme"), "manual", "NSWEEP", self.line("NSWEEP"), f"NSWEEP = {nsweep}")
        self.put(("sweep", "quantity"), q, "NSWEEP", self.line("NSWEEP"), "NSWEEP: the extrapolation parameter")
        if all(set(p) == {q} for p in points):
            self.put(("sweep", "values"), [p[q][0] for p in points], "NSWEEP", self.line("NSWEEP"),
                     "the later data sets")
            for j, p in enumerate(points):
                self.origin[("sweep", "values", j)] = (p[q][1], p[q][2])
            return
        self.put(("sweep", "points"), [{k: v[0] for k, v in p.items()} for p in points], "NSWEEP",
                 self.line("NSWEEP"), "the later data sets")
        for j, p in enumerate(points):
            for k, v in p.items():
                self.origin[("sweep", "points", j, k)] = (v[1], v[2])

    # -- output and the one-to-one variables --
    def output(self):
        s = self.s
        if s.given("STEPS") and s.given("DELMAX"):
            self.fail(self.line("DELMAX"), "DELMAX", "enter only one of STEPS, DELMAX (l. 1465)")
            self.skip.add("DELMAX")
            return
        if not s.given("STEPS") and not s.given("DELMAX"):
            self.put(("output", "interval"), quantity(50, "d"), comment="DELMAX default, 50 days (l. 1466)")

    def simple(self):
        s = self.s
        sections = {"level1": self.has_level1, "level2": self.has_level2, "sweep": self.has_sweep,
                    "output": True, "model": True}
        for var in VARIABLES:
            if not var.key or not s.given(var.name) or var.unsupported:
                continue
            if var.name == "NDEM":
                continue  # model.dimensions, written by model()
            head = var.key[0]
            if var.name in self.skip or head == "vehicle" and not self.electric:
                continue  # reported by the section that reads it
            if head == "vehicle" and not self.sections.get(var.key[:2]):
                continue  # reported by launch_and_capture_checks
            if head == "initial_state" and not self.earth_fixed:
                continue  # reported by initial_state
            if head in sections and not sections[head]:
                what = {"level1": "a level-1 problem (NOPT != 0 or IA, l. 1489-1512)",
                        "level2": "level 2 (IAA without SVALUE, l. 1514-1522)",
                        "sweep": "a sweep (NSWEEP, or IAA with SVALUE, l. 1524-1544)"}[head]
                self.fail(self.line(var.name), var.name, f"used only by {what}")
                continue
            if var.name == "ERRBAR" and self.doc.get("sweep", {}).get("scheme") == "manual":
                self.fail(self.line(var.name), var.name, "used only by the automatic sweep (l. 1202)")
                continue
            unit = Q.get(var.quantity).unit if var.quantity else (var.unit or "1")
            value = s.get(var.name)
            self.put(var.key, value if var.type in ("logical", "int") else quantity(value, unit), var.name,
                     self.line(var.name), var.name)
        # NBODY integrates with its RK4, every variable (partials included) in the step test
        integ = self.doc.setdefault("model", {}).setdefault("integrator", {})
        integ.setdefault("use", "nbody-rk4")
        integ.setdefault("error_test", "all")
        if s.given("EREF") and not s.given("ERLIMT"):
            self.put(("model", "integrator", "erlimt"), ERLIMT_NBODY, "EREF", self.line("EREF"),
                     "ERLIMT default (l. 1457), not the plugin's 3 EREF")

    # -- YAML and its check by the case loader --
    def load(self, name) -> tuple[str, Case | None]:
        file = self.deck.file  # the case comes from the deck; its own YAML lines are traced back below
        dropped = {_render(path) for path in self.reported}
        for _ in range(40):
            text = dump(self.doc, self.comments)
            try:
                return text, loads_case(text, file, self.registry)
            except CaseError as exc:
                path = self._source(exc.key)
                if path is not None and _render(path) in dropped:
                    return text, None  # a value that is missing because it was reported
                if path is None:
                    if exc.key not in dropped:  # not the consequence of a value reported and dropped
                        self.fail(None, "", f"the converted case does not load: "
                                  f"{exc.key + ': ' if exc.key else ''}{exc.detail}")
                    return text, None
                dropped.add(_render(path))
                line, variable = self.origin[path]
                self.fail(line, variable, exc.detail)
                self._drop(path)
        return dump(self.doc, self.comments), None

    def _source(self, key):
        """The longest key path written from the deck that ``key`` (the loader's path) is in."""
        if not key:
            return None
        best = None
        for path in self.origin:
            text = _render(path)
            if key == text or key.startswith(text + ".") or key.startswith(text + "["):
                if best is None or len(text) > len(_render(best)):
                    best = path
        return best

    def _drop(self, path):
        node = self.doc
        for k in path[:-1]:
            node = node[k]
        if isinstance(node, list):
            node.pop(path[-1])
        else:
            node.pop(path[-1], None)
        for p in [p for p in self.origin if p[:len(path)] == path]:
            del self.origin[p]


TOP_KEYS = ("schema", "name", "reference", "description", "epoch", "model", "vehicle", "initial_state", "costates",
            "events", "level1", "level2", "sweep", "output")
VEHICLE_KEYS = ("electric", "launch", "spiral", "capture", "tankage_factor", "structure_factor", "aerodynamics",
                "stages")
STAGE_KEYS = ("duration", "end_time", "mass", "mass_drop", "isp", "thrust_to_weight", "flow_rate", "steering",
              "coast", "fixed_angles", "alpha_table", "alpha_reference", "beta", "step", "reference_area",
              "exit_area")


def _ordered(mapping: dict, keys) -> dict:
    """``mapping`` with ``keys`` first, in that order (a list keeps its identity)."""
    out = {k: mapping[k] for k in keys if k in mapping}
    out.update({k: v for k, v in mapping.items() if k not in out})
    return out


def _render(path) -> str:
    out = ""
    for k in path:
        out += f"[{k + 1}]" if isinstance(k, int) else (f".{k}" if out else str(k))
    return out


def _header(file, c: ImportedCase) -> str:
    lines = [f"# Imported from the NBODY deck {Path(file).name} by `workbench import-nbody`"
             f" (data set at line {c.line})."]
    if c.problems:
        lines.append("# Not converted (deck:line: variable: reason):")
        lines += [f"#   {p.text(Path(file).name)}" for p in c.problems]
    return "\n".join(lines) + "\n"
