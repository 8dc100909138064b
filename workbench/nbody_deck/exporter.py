"""Case -> NBODY deck: the subset of cases that NBODY's input section (l. 1265-1544) can express.

:func:`export_case` writes one NAMELIST data set (``&NBODY ... /``), and for a manual sweep
one more per sweep point (fig. 2: only the new values). Values are in the deck's units
(the catalogue's entry units: s, kg, deg, kW, ...), each the shortest decimal that the
importer reads back to the same SI value, so that deck -> case -> deck -> case is the
identity on this subset.

What the deck cannot say is listed in the ``notes`` (key: reason) and heads the deck as
comments: plugins other than NBODY's own (``nbody-rk4``, ``nbody-hybrid``,
``nbody-univariate``) or their non-default options, workbench extensions without an NBODY
input (engine specific weights, bounds and step controls of level 2 and sweeps, grids,
``print_at``), per-stage values that NBODY holds once (COAST, BETA, ALF, ALFCOE, ALPHAC),
a constant specified angle other than 0, and quantities with no COMMON location.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .. import quantities as Q
from ..case.electric import DEFAULT_B, DEFAULT_D, optimize_pair
from ..case.loader import preset_fill
from ..case.model import Case
from ..registry import default_registry
from ..units import parse_unit
from . import locations as L
from .importer import DOUBLE_WORDS, ENDX_ACTIONS, OPTIMIZE
from .variables import BODIES, BY_NAME, VARIABLES


@dataclass
class DeckExport:
    text: str
    notes: list[tuple[str, str]] = field(default_factory=list)  # (case key, why it is not in the deck)

    def messages(self, file: str) -> list[str]:
        return [f"{file}: {key}: {why}" for key, why in self.notes]


def deck_value(si: float, unit: str) -> float:
    """The value in the deck's ``unit``, as the shortest decimal that reads back to ``si``."""
    factor = parse_unit(unit)[0] if unit and unit != "1" else 1.0
    v = si / factor
    for p in range(1, 18):
        d = float(f"{v:.{p}g}")
        if d * factor == si:
            return d
    return v


def fortran(v) -> str:
    """A Fortran constant: ``T``/``F``, an integer, or a real such as ``4.32E7``."""
    if isinstance(v, bool):
        return "T" if v else "F"
    if isinstance(v, int):
        return str(v)
    from .yamltext import number

    return number(float(v)).upper()


class _Deck:
    def __init__(self, case: Case):
        self.case = case
        self.inputs = case.inputs
        self.sets: list[list[tuple[str, int, list, str]]] = [[]]
        self.notes: list[tuple[str, str]] = []

    def put(self, name, values, start=1, comment="", data_set=0):
        values = values if isinstance(values, list) else [values]
        self.sets[data_set].append((name, start, values, comment))

    def note(self, key, why):
        self.notes.append((key, why))

    def q(self, name, unit=None):
        """An input in the deck's unit (the quantity's entry unit)."""
        return deck_value(self.inputs[name], unit if unit is not None else Q.get(name).unit)

    def text(self) -> str:
        c = self.case
        lines = [f"! {c.name}"]
        if c.reference:
            lines.append(f"! {c.reference}")
        lines.append(f"! Exported by `workbench export-nbody`{' from ' + c.file if c.file else ''}.")
        if self.notes:
            lines.append("! Not expressed in NBODY's input (case key: reason):")
            lines += [f"!   {k}: {why}" for k, why in self.notes]
        for ds in self.sets:
            lines.append("&NBODY")
            for name, start, values, comment in ds:
                head = f"{name}({start})=" if start != 1 else f"{name}="
                text = f" {head}{', '.join(fortran(v) for v in values)},"
                lines.append(f"{text:<40} ! {comment}" if comment else text)
            lines.append("/")
        return "\n".join(lines) + "\n"


def export_case(case: Case, registry=None) -> DeckExport:
    """The deck of a case, and what of the case it cannot express."""
    registry = registry or default_registry()
    d = _Deck(case)
    _model(d, registry)
    nopt = _nopt(d)
    _stages(d, nopt)
    _electric(d)
    _initial_state(d)
    _costates(d)
    _events(d)
    targets = _level1(d, nopt)
    _level2(d, targets, registry)
    _sweep(d, targets)
    _output(d)
    return DeckExport(d.text(), d.notes)


def _defaults(registry, kind, use) -> bool:
    """True if a ``use:`` block leaves every option at its default."""
    cls = registry.get(kind, use.name)
    return all(use.options.get(o.name, o.default) == o.default for o in getattr(cls, "options", ()))


def _model(d, registry):
    c = d.case
    if c.dimensions != 2:
        d.put("NDEM", c.dimensions, comment="model.dimensions")
    body = c.central_body
    perturbers: list[str] = []
    for f in c.forces:
        if f.name == "n-body":  # NUMBOD(2..7), XMASS (COMMON 1063), every body in the adjoints (KBODYS)
            listed = [b for b in f.options["bodies"] if b in BODIES and b != body]
            perturbers = listed[:6]
            if len(listed) > 6 or len(listed) < len(f.options["bodies"]):
                d.note("model.forces.n-body.bodies", "NBODY takes up to six perturbing bodies of its list "
                       f"(1-11): {', '.join(perturbers)} written")
            if c.initial_form == "ephemeris":
                d.note("model.forces.n-body", "NBODY's EPHEM start is a two-body problem (l. 1406): the "
                       "perturbations are not expressed")
                perturbers = []
                continue
            if f.options.get("xmass", 1.0) != 0.0:
                d.put("XMASS", f.options.get("xmass", 1.0), comment="model.forces.n-body.xmass")
            d.put("KBODYS", 1 + len(perturbers), comment="every body in the adjoint equations")
            if not f.options.get("origin_shifts"):
                d.note("model.forces.n-body.origin_shifts", "NBODY shifts the origin at every sphere of influence "
                       "of its n-body runs (l. 981); the case keeps its origin")
        elif f.name == "point-mass":
            if f.options.get("mu") is not None:
                d.note("model.forces.point-mass.mu", "NBODY takes mu from Table I")
        elif f.name in ("oblate-earth", "earth-rotation"):
            d.put("OBLATE" if f.name == "oblate-earth" else "ROTATE", True, comment=f.name)
            if not _defaults(registry, "forces", f):
                d.note(f"model.forces.{f.name}", "NBODY's constants are Table I's: the options are not expressed")
        elif f.name == "aerodynamics":
            if not _defaults(registry, "forces", f):
                d.note("model.forces.aerodynamics", "NBODY's atmosphere is the 1962 U.S. Standard (WICAO)")
            aero = any(k.endswith((".reference_area", ".exit_area")) for k in d.inputs) or any(c.mach_tables)
            if not aero:
                d.note("model.forces.aerodynamics", "NBODY has no switch for the atmosphere: it acts through REFA, "
                       "AEXIT and the Mach tables, which this case leaves out")
        else:
            d.note(f"model.forces.{f.name}", "no NBODY input for this force model")
    if perturbers:
        d.put("NUMBOD", [BODIES.index(b) + 1 for b in [body] + perturbers], comment="origin and perturbing bodies")
    elif body != "sun" and c.initial_form != "ephemeris":
        d.put("NUMBOD", BODIES.index(body) + 1, comment=f"origin body: {body}")
    if c.adjoints == "full" and any(f.name in ("oblate-earth", "aerodynamics") for f in c.forces):
        d.note("model.adjoints", "NBODY's costate equations leave out the Earth and air terms (l. 462): "
               "the deck runs the reduced adjoints")
    it = c.integrator
    if it.options.get("error_test", "all") != "all":
        d.note("model.integrator.error_test", "NBODY's step-size test includes the partials (error_test: all)")
    if it.name != "nbody-rk4":
        d.note("model.integrator", f"NBODY integrates with its RK4 only, not {it.name!r}")
        return
    eref, erlimt, steps = it.options.get("eref"), it.options.get("erlimt"), it.options.get("max_steps")
    if eref != BY_NAME["EREF"].default:
        d.put("EREF", eref, comment="model.integrator.eref")
    if erlimt is not None:  # written even at NBODY's 3e-4: left out, it would read as the plugin's 3 EREF
        d.put("ERLIMT", erlimt, comment="model.integrator.erlimt")
    elif eref != BY_NAME["EREF"].default:
        d.put("ERLIMT", 3.0 * eref, comment="3 EREF, the plugin's default (NBODY's is 3e-4)")
    if steps is not None and steps != BY_NAME["STPMX"].default:
        d.put("STPMX", steps, comment="model.integrator.max_steps")


def _nopt(d) -> int:
    """NOPT of the optimally steered stages: the level-1 preset, negative where the case
    asks for finite-difference partials that the preset would not use (Table IV note a)."""
    l1 = d.case.level1
    optimal = any(s.steering == "optimal" for s in d.case.stages)
    if l1 is None:
        return 6 if optimal else 0
    nopt = l1.preset
    if nopt == 0 and optimal:
        d.note("level1.preset", "an optimally steered stage needs NOPT != 0 in NBODY: written as NOPT 6 (free-optimal)")
        nopt = 6
    if l1.partials == "finite-difference" and not l1.optimize and nopt:
        nopt = -nopt
    elif l1.partials == "integrated":
        d.note("level1.partials", "NBODY integrates the partials for NOPT 1-5 and differences them otherwise; "
               "'integrated' is not written")
    return nopt


def _same(d, key, values, what):
    """The one value NBODY holds for a per-stage key, or None (with a note) if stages differ."""
    distinct = []
    for v in values:
        if v not in distinct:
            distinct.append(v)
    if len(distinct) > 1:
        d.note(f"vehicle.stages[*].{key}", f"NBODY holds one {what} for every stage; the stages differ")
        return None
    return distinct[0] if distinct else None


def _stages(d, nopt):
    c, inp = d.case, d.inputs
    for st in c.stages:
        i = st.index
        sp = f"vehicle.stages[{i}]"
        d.put("TB", d.q(f"stage[{i}].duration"), i, f"{sp}.duration")
        if st.mass_input == "set" and not (i == 1 and st.thrust_input == "power"):
            if not (i == 1 and inp[f"stage[{i}].mass"] == 1.0):
                d.put("VMASS", d.q(f"stage[{i}].mass"), i, f"{sp}.mass")
        elif st.mass_input == "drop":
            d.put("VMASS", -d.q(f"stage[{i}].mass_drop"), i, f"{sp}.mass_drop")
        thrusting = st.thrust_input != "none"
        if thrusting or inp.get(f"stage[{i}].isp", 1.0) != 1.0:
            d.put("ISP", d.q(f"stage[{i}].isp"), i, f"{sp}.isp")
        if st.thrust_input == "thrust_to_weight":
            d.put("TW", d.q(f"stage[{i}].thrust_to_weight"), i, f"{sp}.thrust_to_weight")
        elif st.thrust_input == "flow_rate":
            d.put("PFLOW", d.q(f"stage[{i}].flow_rate"), i, f"{sp}.flow_rate")
        if st.steering == "optimal" and nopt:
            d.put("NOPT", nopt, i, f"{sp}.steering: optimal")
        elif st.steering == "none" and thrusting:
            d.note(f"{sp}.steering", "a thrusting stage without steering has no NBODY form (NOPT 0 thrusts along ALFCOE)")
        if st.steering == "specified" and st.alpha != 0.0 and not st.alpha_table:
            d.note(f"{sp}.alpha", "NBODY's specified angle is the ALFCOE table (eq. (41)); a constant alpha other "
                   "than 0 is a one-interval table, not written")
        if st.step is not None:
            d.put("STEP", deck_value(st.step, "s"), i, f"{sp}.step")
        for key, var in (("reference_area", "REFA"), ("exit_area", "AEXIT")):
            if f"stage[{i}].{key}" in inp and inp[f"stage[{i}].{key}"] != 0.0:
                d.put(var, d.q(f"stage[{i}].{key}"), i, f"{sp}.{key}")
        if inp.get(f"stage[{i}].engine_specific_weight", 0.0) != 0.0:
            d.note(f"{sp}.engine_specific_weight", "no NBODY input: NBODY folds the engine masses into STRUCT "
                   "(l. 2531-2535)")
    optimal = [s for s in c.stages if s.steering == "optimal"]
    specified = [s for s in c.stages if s.steering == "specified"]
    coast = _same(d, "coast", [s.coast for s in optimal], "COAST")
    if coast is False:
        d.put("COAST", False, comment="vehicle.stages[*].coast")
    angles = _same(d, "fixed_angles", [s.fixed_angles for s in optimal], "ALF")
    if angles:
        d.put("ALF", [deck_value(a, "deg") for a in angles], comment="vehicle.stages[*].fixed_angles")
    table = _same(d, "alpha_table", [s.alpha_table for s in specified], "ALFCOE")
    if table:
        units = ("s", "deg", "deg/s", "deg/s^2")
        d.put("ALFCOE", [deck_value(w, units[k % 4]) for k, w in enumerate(table)], comment="alpha_table")
    referenced = [s for s in c.stages if s.steering == "specified" or s.fixed_angles]
    circ = [s.alpha_reference == "circumferential" for s in referenced]
    if any(s.alpha_reference == "circumferential" for s in c.stages if s not in referenced) or \
            (circ and any(circ) and not all(circ)):
        d.note("vehicle.stages[*].alpha_reference", "NBODY holds one ALPHAC for every stage; the stages differ")
    elif circ and all(circ):
        d.put("ALPHAC", True, comment="alpha_reference: circumferential")
    beta = _same(d, "beta", [s.beta for s in c.stages], "BETA")
    if beta:
        d.put("BETA", deck_value(beta, "deg"), comment="vehicle.stages[*].beta")
    for key, var in (("vehicle.tankage_factor", "KE"), ("vehicle.structure_factor", "STRUCT")):
        if key in inp:
            d.put(var, d.q(key), comment=key)
    for table, var in zip(c.mach_tables, ("CD0C", "CDIC", "CLC")):
        if table:
            d.put(var, [deck_value(w, "1") for w in table], comment="vehicle.aerodynamics")


def _electric(d):
    c, inp = d.case, d.inputs
    e = c.electric
    if e is None:
        return
    if e.solar:
        d.put("SOLAR", True, comment="vehicle.electric.solar")
    if e.jettison:
        d.put("DISPO", True, comment="vehicle.electric.jettison")
    if e.power_input:
        d.put("POWER", d.q("electric.power"), comment="vehicle.electric.power")
    if "electric.reference_mass" in inp:
        d.put("BOOSTM", d.q("electric.reference_mass"), comment="vehicle.electric.reference_mass")
    # ALFPOW always: any electric input makes the model part of the case again on import
    d.put("ALFPOW", d.q("electric.alpha_ps"), comment="vehicle.electric.alpha_ps")
    if inp["electric.efficiency_b"] != DEFAULT_B:
        d.put("BE", d.q("electric.efficiency_b"), comment="vehicle.electric.efficiency.b")
    if inp["electric.efficiency_d"] != DEFAULT_D:
        d.put("DE", d.q("electric.efficiency_d"), comment="vehicle.electric.efficiency.d")
    for on, section in ((e.launch, "launch"), (e.capture, "capture")):
        if not on:
            continue
        for var in VARIABLES:
            if var.key[:2] == ("vehicle", section) and var.quantity in inp:
                value = d.q(var.quantity)
                if value or var.name in ("VB1", "VB2", "RRAT1", "RRAT2", "VJET1", "VJET2", "K1"):
                    d.put(var.name, value, comment=var.quantity)
        if section == "launch":
            d.put("VC1", d.q("launch.circular_speed"), comment="launch.circular_speed")
    if e.spiral:
        d.put("SPIR", True, comment="vehicle.spiral")
        d.put("VC1", d.q("spiral.circular_speed"), comment="spiral.circular_speed")


def _initial_state(d):
    c = d.case
    if c.initial_form == "earth-fixed":
        d.put("MODEI", 4, comment="initial_state.earth_fixed")
        for var in VARIABLES:
            if var.key[:2] == ("initial_state", "earth_fixed"):
                value = d.q(var.quantity)
                if value or var.name in ("LAT", "LONG", "ELEV", "AZI"):
                    d.put(var.name, value, comment=var.quantity)
        return
    elements = getattr(c.formulation, "name", "cowell") == "orbit-elements"
    if "epoch" in c.inputs:  # DTOFFJ + TOFFT (l. 1359-1364): the Julian date, here of TDB
        from ..epochs import julian_date

        jd = julian_date(c.inputs["epoch"])
        d.put("DTOFFJ", float(int(jd)), comment="epoch (TDB)")
        d.put("TOFFT", jd - int(jd), comment="epoch, fraction of the day")
    if c.initial_form == "ephemeris":  # EPHEM = T, NUMBOD = 1, departure, arrival (l. 1402-1408)
        from ..ephemerides import NBODY_INDEX

        arrival = c.level1.arrival if c.level1 is not None else None
        d.put("EPHEM", True, comment="initial_state.ephemeris")
        d.put("NUMBOD", [1, NBODY_INDEX[c.departure_body]] + ([NBODY_INDEX[arrival.body]] if arrival else []),
              comment="origin, departure and arrival bodies")
        d.note("initial_state.ephemeris", "NBODY's EPHEM takes its own mean elements of date and the bodies' "
               "centres (no distance or speed offset, no model.ephemeris)")
        return
    if c.initial_form == "elements":  # MODEI = -1 (1 with element integration), rad and m
        d.put("MODEI", 1 if elements else -1, comment="initial_state.elements")
        for var, key in (("E", "eccentricity"), ("OMEGA", "argument_of_pericenter"), ("NODE", "node"),
                         ("INCL", "inclination"), ("MA", "mean_anomaly"), ("RECTUM", "semilatus_rectum")):
            d.put(var, c.inputs[f"elements.{key}"], comment=f"initial_state.elements.{key}")
        return
    if elements:
        d.put("MODEI", -2, comment="model.formulation: orbit-elements (rectangular input)")
    d.put("R", [d.q(f"initial.{a}") for a in "xyz"], comment="initial_state.position")
    d.put("V", [d.q(f"initial.v{a}") for a in "xyz"], comment="initial_state.velocity")


def _costates(d):
    c, inp = d.case, d.inputs
    if c.level1 is not None and c.level1.start is not None:
        d.note("costates", "costates: auto has no NBODY input (NBODY needs LAMDA or PS...): run the case and "
               "write its solution's costates into the case")
        return
    if c.costate_form == "alternative":
        if inp["psi0"] == 0.0:
            d.note("costates.psi0", "NBODY uses the alternative set only when PS != 0 (l. 1439)")
        for var, key, default in (("PS", "psi0", None), ("DPS", "psi_dot0", 0.0), ("KAPPA", "kappa0", 0.0),
                                  ("DKAPPA", "kappa_dot0", 0.0), ("LAM", "lambda0", 1.0)):
            if inp[key] != default:
                d.put(var, d.q(key), comment=f"costates.{key}")
        return
    names = ([f"costate.lambda_v.{a}" for a in "xyz"] + [f"costate.lambda_r.{a}" for a in "xyz"]
             + ["costate.lambda_m"])
    lam = [inp.get(n, 0.0) for n in names]
    if any(lam):
        d.put("LAMDA", [d.q(n) for n in names], comment="costates: lambda_v, lambda_r, lambda_m")


def _events(d):
    c = d.case
    coasting = any(s.steering == "optimal" and s.coast for s in c.stages)
    fixed = any(s.fixed_angles for s in c.stages)
    free = [1, 2] + ([3] if not fixed else []) + [4] + ([5] if not coasting else [])
    for j, ev in enumerate(c.events):
        key = f"events[{j + 1}]"
        loc = L.location_of(ev.quantity)
        if loc is None:
            d.note(key, f"{ev.quantity!r} has no COMMON location for LOOKX")
            continue
        if not free:
            d.note(key, "NBODY has five interrupts, LOOKX(3)-(5) taken by ALF, n-body and coast searches (l. 1476)")
            continue
        i = free.pop(0)
        d.put("LOOKX", -loc if ev.once else loc, i, f"{key}: {ev.quantity}")
        if ev.target != 0.0:
            d.put("XLOOK", deck_value(ev.target, Q.get(ev.quantity).unit), i, f"{key}.equals")
        if ev.action != "continue":
            d.put("ENDX", {a: k for k, a in ENDX_ACTIONS.items()}[ev.action], i, f"{key}.action")
        if ev.armed_quantity:
            if ev.armed_quantity != "time":
                sw = L.location_of(ev.armed_quantity)
                if sw is None:
                    d.note(f"{key}.armed_when", f"{ev.armed_quantity!r} has no COMMON location for LOOKSW")
                    continue
                d.put("LOOKSW", sw, i, f"{key}.armed_when")
            d.put("SWLOOK", deck_value(ev.armed_above, Q.get(ev.armed_quantity).unit), i, f"{key}.armed_when.above")


def _level1(d, nopt) -> tuple[str, ...]:
    c = d.case
    l1 = c.level1
    if l1 is None:
        return ()
    opt_pairs = [optimize_pair(k, c.stages[0].thrust_input) for k in l1.optimize]
    opt_unknowns = {u for u, _ in opt_pairs}
    opt_conditions = {m for _, m in opt_pairs}
    vary = [v for v in l1.vary if v not in opt_unknowns]
    match = [m for m in l1.match if m.quantity not in opt_conditions]
    auto_vary, auto_match = preset_fill(l1.preset, c.dimensions)
    if auto_vary:
        first = next((s for s in c.stages if s.steering == "optimal"), c.stages[0])
        if not first.coast:
            auto_vary[0] = f"stage[{first.index}].{first.thrust_input}"
        if vary != auto_vary:
            d.note("level1.vary", f"NOPT {l1.preset} fills IA itself ({', '.join(auto_vary)}); the other "
                   f"variables are not written")
        if [m.quantity for m in match[:len(auto_match)]] != auto_match or len(match) > len(auto_match):
            d.note("level1.match", f"NOPT {l1.preset} fills IB itself ({', '.join(auto_match)})")
    else:
        ia = []
        for v in vary:
            loc = L.location_of(v)
            if loc is None:
                d.note("level1.vary", f"{v!r} has no COMMON location for IA")
            else:
                ia.append(loc)
        if ia:
            d.put("IA", ia, comment="level1.vary")
        ib = []
        for m in match:
            loc = L.location_of(m.quantity)
            if loc is None:
                d.note(f"level1.match.{m.quantity}", "no COMMON location for IB")
            else:
                ib.append(loc)
        if ib:
            d.put("IB", ib, comment="level1.match")
    desire = [deck_value(m.target, Q.get(m.quantity).unit) for m in match]
    while desire and desire[-1] == 0.0:
        desire.pop()  # trailing zeros are NBODY's default
    if desire:
        d.put("DESIRE", desire, comment="level1.match targets")
    for k, m in enumerate(match, 1):
        if m.weight is not None:
            d.put("WEIGHT", deck_value(m.weight, Q.get(m.quantity).unit), k, f"level1.match.{m.quantity}.weight")
    for var, key in OPTIMIZE:
        if key in l1.optimize:
            d.put(var, True, comment=f"level1.optimize: {key}")
    if l1.nbvp is not None:
        d.put("NBVP", l1.nbvp, comment="level1.nbvp")
    for var, value in (("TOLER", l1.tolerance), ("ERSTAR", l1.erstar), ("MAXNUM", l1.maxnum)):
        if value != BY_NAME[var].default:
            d.put(var, value, comment=f"level1.{BY_NAME[var].key[-1]}")
    if l1.perturbation != -1e-4 or l1.search_step != -1e-2:
        d.note("level1.perturbation", "PERTNR and PERTEN are not inputs of NBODY's input section")
    if l1.solver.name != "nbody-hybrid":
        d.note("level1.solver", f"NBODY's level 1 is its hybrid search, not {l1.solver.name!r}")
    return tuple(m.quantity for m in match)


def _location(d, name, targets, key):
    loc = L.location_of(name, targets)
    if loc is None:
        d.note(key, f"{name!r} has no COMMON location")
    return loc


def _level2(d, targets, registry):
    l2 = d.case.level2
    if l2 is None:
        return
    iaa = []
    for k, v in enumerate(l2.vary, 1):
        loc = _location(d, v.quantity, targets, f"level2.vary[{k}]")
        if loc is None:
            continue
        iaa.append(loc)
        if v.perturbation != BY_NAME["PERT2"].default_at(k):
            d.put("PERT2", v.perturbation, len(iaa), f"level2.vary[{k}].perturbation")
        if v.low is not None or v.high is not None:
            d.note(f"level2.vary[{k}]", "NBODY's level 2 has no bounds")
    if iaa:
        d.put("IAA", iaa, comment="level2.vary")
    if l2.objective != "payload_ratio":
        loc = _location(d, l2.objective, targets, "level2.objective")
        if loc:
            d.put("IBB", loc, comment=f"level2.objective: {l2.objective}")
    if l2.tolerance != BY_NAME["TOL2"].default:
        d.put("TOL2", l2.tolerance, comment="level2.tolerance")
    if l2.maxnum is not None:
        d.note("level2.maxnum", "NBODY's MAXNUM counts both levels: write level1.maxnum")
    if (l2.max_error, l2.max_cutbacks, l2.falter_runs) != (0.3, 6, None):
        d.note("level2", "max_error, max_cutbacks and falter_runs are the program's own in NBODY")
    if l2.optimizer.name != "nbody-univariate" or not _defaults(registry, "optimizers", l2.optimizer):
        d.note("level2.optimizer", "NBODY's level 2 is its univariate search")


def _sweep(d, targets):
    c = d.case
    sw = c.sweep
    if sw is None:
        return
    default_criterion = c.level2.objective if c.level2 else "payload_ratio"
    if sw.scheme == "grid":
        d.note("sweep", "a grid of points has no NBODY form")
        return
    if sw.scheme in ("automatic", "multidimensional"):
        locs = [_location(d, q, targets, "sweep") for q in sw.quantities]
        if None in locs:
            return
        d.put("IAA", locs, comment=f"sweep ({sw.scheme}): {', '.join(sw.quantities)}")
        values = [v[0] for v in sw.values] if sw.scheme == "automatic" else list(sw.values[0])
        units = [Q.get(q).unit for q in sw.quantities] * (len(values) if sw.scheme == "automatic" else 1)
        d.put("SVALUE", [deck_value(v, u) for v, u in zip(values, units)], comment="sweep values")
        if sw.print_at != (1.0,):
            d.note("sweep.print_at", "the multidimensional sweep prints at l_s = 1 only in NBODY")
        if sw.target_error != BY_NAME["ERRBAR"].default:
            d.put("ERRBAR", sw.target_error, comment="sweep.target_error")
    else:  # manual: NSWEEP in the first data set, the new values in the later ones (fig. 2)
        loc = _location(d, sw.parameter, targets, "sweep.quantity")
        if loc is None:
            return
        d.put("NSWEEP", loc, comment=f"sweep.quantity: {sw.parameter}")
        previous = None
        for j, row in enumerate(sw.values):
            d.sets.append([])
            for q, v in zip(sw.quantities, row):
                if previous is not None and previous[sw.quantities.index(q)] == v and q != sw.parameter:
                    continue
                if j == 0 and q != sw.parameter and v == _own(d, q, targets):
                    continue
                var, index = _variable_at(L.location_of(q, targets))
                if var is None:
                    d.note("sweep.points", f"{q!r} has no input variable")
                    continue
                d.put(var, deck_value(v, Q.get(q).unit), index, f"sweep point {j + 1}: {q}", data_set=len(d.sets) - 1)
            previous = row
    if sw.fit_points != BY_NAME["MAXPTS"].default:
        d.put("MAXPTS", sw.fit_points, comment="sweep.fit_points")
    if sw.fit_order != BY_NAME["MORDER"].default:
        d.put("MORDER", sw.fit_order, comment="sweep.fit_order")
    if sw.criterion != default_criterion:
        loc = _location(d, sw.criterion, targets, "sweep.criterion")
        if loc:
            d.put("IBB", loc, comment=f"sweep.criterion: {sw.criterion}")
    if (sw.max_error, sw.first_step, sw.max_growth, sw.max_cutbacks, sw.falter_runs, sw.workers) != \
            (0.3, 0.01, 3.0, 8, None, None):
        d.note("sweep", "max_error, first_step, max_growth, max_cutbacks, falter_runs and workers are the "
               "program's own in NBODY")


def _own(d, q, targets):
    if q.startswith(Q.TARGET_PREFIX):
        base = q[len(Q.TARGET_PREFIX):]
        return next(m.target for m in d.case.level1.match if m.quantity == base)
    return d.inputs.get(q)


def _variable_at(loc):
    """(input variable, element) of a COMMON location (R and V hold two words an element)."""
    if loc is None:
        return None, 1
    for var in VARIABLES:
        start = var.location
        if start is None:
            continue
        stride = 2 if var.name in DOUBLE_WORDS else 1
        if start <= loc < start + var.size * stride and (loc - start) % stride == 0:
            return var.name, (loc - start) // stride + 1
    return None, 1


def _output(d):
    c = d.case
    if c.output_steps:
        d.put("STEPS", c.output_steps, comment="output.steps")
    elif c.output_interval:
        if c.output_interval != BY_NAME["DELMAX"].default:
            d.put("DELMAX", deck_value(c.output_interval, "s"), comment="output.interval")
    else:
        d.note("output", "NBODY prints every DELMAX = 50 days unless STEPS or DELMAX says otherwise (l. 1466)")
