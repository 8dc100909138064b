"""Load and validate a case file (YAML) into a frozen :class:`~workbench.case.model.Case`.

Every error names the file, the line, the key path, the bad value and what is allowed,
e.g. ``cases/x.yaml:14: vehicle.stages[1].isp: expected a value > 0 s, got 'fast'``.
Values may carry units (``500 d``, ``29.7847 km/s``); bare numbers are in the unit the
key documents (NBODY's: SI, with angles in degrees).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from types import MappingProxyType

from .. import quantities as Q
from ..errors import MAX_INPUT_BYTES, CaseError, PluginError, WorkbenchError, read_text
from ..options import INT_LIMIT, case_folder, validate as validate_options
from ..registry import Registry, default_registry, singular
from ..units import UnitError, parse_value, si_unit_of
from ..yamlio import load as load_yaml
from . import electric as electric_sections
from . import launch
from . import schema as case_schema
from . import thrust_program
from .electric import SECTION_DECLS as ELECTRIC_SECTIONS
from .launch import AERODYNAMICS, EARTH_FIXED, STAGE_EXTRA_KEYS, VEHICLE_FACTOR_KEYS
from .schema import ROOT as ROOT_PATH, Key, Section
from .thrust_program import STAGE_PROGRAM_KEYS
from .model import (DEFAULT_SOLVER, ArrivalSpec, Case, CostatesSpec, EventSpec, ExportSpec, InitialSpec,
                    Level1Spec, Level2Spec, Level2Variable, MatchSpec, OutputSpec, PluginUse, StageSpec, StartSpec,
                    SweepSpec, VehicleSpec, force_labels)

SCHEMA = 1
PRESETS = {
    "free": 0,
    "cartesian-rendezvous": 1,
    "polar-rendezvous": 2,
    "optimum-angle-rendezvous": 3,
    "flyby": 4,
    "optimum-angle-flyby": 5,
    "free-optimal": 6,
    "free-optimum-angle": 7,
}
SUPPORTED_PRESETS = (0, 1, 2, 3, 4, 5, 6, 7)
# level1.optimize (OPTC, OPTA, OPTVB1, OPTVB2, l. 1507-1512)
OPTIMIZE_KEYS = ("flow_rate", "isp", "launch_speed", "retro_speed")
# the keys of the sweep section common to every scheme (SWEEP_KEYS, below the declarations, has the others)
_SWEEP_COMMON = ("scheme", "criterion", "fit_order", "fit_points", "falter_runs")
ARRIVAL_TARGETS = ("position", "velocity", "both")
START_METHODS = ("homotopy", "multistart", "both")
START_DRAWS = ("orbit-rate", "sphere")  # where costates: auto draws its starts (CostateStarts.draw)


class _Ctx:
    """Locates errors: file name, line marks, and the key path being read."""

    def __init__(self, file, marks, plugin_sections=(), broken=()):
        self.file, self.marks = file, marks
        self.broken = tuple(broken)  # plugins that could declare sections but failed to load
        # sections plugins declare, by the path of the section that holds them ("" at the top)
        self.nested: dict[str, list[Section]] = {}
        for sec in plugin_sections:
            self.nested.setdefault(sec.parent, []).append(sec)

    def allowed(self, decl: Section, scheme=None) -> tuple[str, ...]:
        """The keys of a declared section, with the sections plugins add inside it."""
        return decl.names(scheme) + tuple(s.name for s in self.nested.get(decl.path, ()) if s.name not in decl.names())

    def key(self, k: Key, mapping, path, **override):
        """Read one declared key by its type (``override`` replaces declared fields)."""
        if override:
            k = replace(k, **override)
        if k.type == "number":
            return self.number(mapping, k.name, path, k.unit, low=k.low, strict_low=k.strict_low, high=k.high,
                               required=k.required, default=k.default)
        if k.type == "flag":
            return self.flag(mapping, k.name, path, k.default)
        if k.type == "choice":
            return self.choice(mapping, k.name, path, k.choices, k.default)
        if k.type == "whole":
            return _whole(self, mapping, k.name, path, k.default, low=1 if k.low is None else int(k.low), high=k.high)
        if k.type == "quantity":
            if k.name not in mapping and k.default is None:
                if k.required:
                    self.fail(mapping, None, path, "missing the quantity name")
                return None
            return _output_quantity(self, mapping, k.name, path, k.default)
        if k.type == "text":
            if k.name not in mapping:
                if k.required:
                    self.fail(mapping, None, path, "missing required value (text)")
                return k.default
            if not isinstance(mapping[k.name], str):
                self.fail(mapping, k.name, path, f"expected text, got {mapping[k.name]!r}")
            return mapping[k.name]
        if k.type == "vector":
            return self.vector(mapping, k.name, path, k.unit, 3)
        raise AssertionError(f"{path}: a {k.type} key is read by its section's own code")

    def section(self, decl: Section, parent, inputs, required=False):
        """A declared section's mapping and its plain keys' values; a key with a quantity
        (``stage[i]`` excepted) becomes that input."""
        path = decl.path
        sec = self.mapping(parent, decl.name, path, required=required)
        self.known(sec, self.allowed(decl), path)
        values = {}
        for k in decl.keys:
            if k.type in ("number", "flag", "choice", "whole", "quantity", "text"):
                values[k.name] = self.key(k, sec, f"{path}.{k.name}")
                if k.quantity and "[i]" not in k.quantity and values[k.name] is not None:
                    inputs[k.quantity] = values[k.name]
        return sec, values

    def fail(self, container, key, path, message):
        line = self.marks.line(container, key) if container is not None else None
        raise CaseError(message, file=self.file, line=line, key=path)

    def mapping(self, parent, key, path, required=False):
        value = parent.get(key) if isinstance(parent, dict) else None
        if value is None:
            if required:
                self.fail(parent, None, path, f"missing section {path!r}")
            return {}
        if not isinstance(value, dict):
            self.fail(parent, key, path, f"expected a mapping, got {value!r}")
        return value

    def known(self, mapping, allowed, path):
        for key in mapping:
            if key not in allowed:
                # a section of a plugin that failed to load is unknown: say which one failed and why
                why = f"; not loaded: {'; '.join(self.broken)}" if self.broken else ""
                self.fail(mapping, key, f"{path}.{key}" if path else key,
                          f"unknown key {key!r} (allowed: {', '.join(allowed)}){why}")

    def number(self, mapping, key, path, unit, low=None, strict_low=False, high=None,
               required=False, default=None):
        present = key < len(mapping) if isinstance(mapping, list) else key in mapping
        if not present or mapping[key] is None:
            if required:
                self.fail(mapping, None, path, f"missing required value ({unit or 'no unit'})")
            return default
        raw = mapping[key]
        try:
            value = parse_value(raw, unit)
        except UnitError as exc:
            self.fail(mapping, key, path, str(exc))
        shown = f" {unit}" if unit and unit != "1" else ""
        if low is not None and (value <= low if strict_low else value < low):
            self.fail(mapping, key, path,
                      f"expected a value {'>' if strict_low else '>='} {low:g}{shown}, got {raw!r}")
        if high is not None and value > high:
            self.fail(mapping, key, path, f"expected a value <= {high:g}{shown}, got {raw!r}")
        return value

    def flag(self, mapping, key, path, default):
        if key not in mapping:
            return default
        if not isinstance(mapping[key], bool):
            self.fail(mapping, key, path, f"expected true or false, got {mapping[key]!r}")
        return mapping[key]

    def choice(self, mapping, key, path, choices, default):
        if key not in mapping:
            return default
        if mapping[key] not in choices:
            self.fail(mapping, key, path,
                      f"expected one of {', '.join(map(str, choices))}, got {mapping[key]!r}")
        return mapping[key]

    def vector(self, mapping, key, path, unit, dims):
        raw = mapping.get(key)
        if raw is None:
            return None
        if not isinstance(raw, list) or len(raw) not in (2, 3):
            self.fail(mapping, key, path, f"expected a list of 2 or 3 values, got {raw!r}")
        out = [self.number(raw, i, f"{path}[{i + 1}]", unit) for i in range(len(raw))]
        if len(out) == 2:
            out.append(0.0)
        if dims == 2 and out[2] != 0.0:
            self.fail(mapping, key, path, "a 2-dimensional case keeps z = 0 (model.dimensions: 2)")
        return out

    def use(self, mapping, key, path, kind, registry, default=None, extra=()):
        if isinstance(mapping, list):
            block = mapping[key]
        else:
            block = mapping.get(key, default)
        if block is None:
            return None
        if isinstance(block, str):
            block = {"use": block}
        if not isinstance(block, dict) or "use" not in block:
            self.fail(mapping, key, path, f"expected a mapping with 'use: <{singular(kind)} name>'")
        if not isinstance(block["use"], str):
            self.fail(block, "use", f"{path}.use", f"expected a {singular(kind)} plugin name (installed: "
                      f"{', '.join(registry.names(kind)) or 'none'}), got {block['use']!r}")
        try:
            cls = registry.get(kind, block["use"])
        except PluginError as exc:
            line = self.marks.line(block, "use") or self.marks.line(mapping, key)
            raise CaseError(str(exc), file=self.file, line=line, key=f"{path}.use") from None

        def where(opt, message):
            self.fail(block, opt, f"{path}.{opt}", message)

        # ``extra``: keys of the block the core reads itself (an exporter's file), not plugin options
        opts = validate_options(getattr(cls, "options", ()), {k: v for k, v in block.items() if k not in extra},
                                where)
        return PluginUse(block["use"], MappingProxyType(opts))


def load_case(path, registry: Registry | None = None) -> Case:
    """Read and validate a case file."""
    return loads_case(read_text(path, "case file"), str(Path(path)), registry)


def loads_case(text: str, file: str | None = None, registry: Registry | None = None) -> Case:
    """Validate case text (``file`` names it in messages).

    Bad input raises :class:`~workbench.errors.CaseError` (or another
    :class:`~workbench.errors.WorkbenchError`); an unexpected exception of the checks
    themselves is reported the same way, naming the file and the section being read,
    so that one odd file never stops ``workbench validate`` or the TUI's case list."""
    if len(text) > MAX_INPUT_BYTES:
        raise CaseError(f"larger than {MAX_INPUT_BYTES >> 10} KiB: not a case file", file=file)
    registry = registry or default_registry()
    data, marks = load_yaml(text, file)
    try:
        with case_folder(file):  # input files named in the case are its folder's
            return _case(data, marks, file, registry)
    except WorkbenchError:
        raise
    except (TypeError, ValueError, KeyError, IndexError, AttributeError, OverflowError, RecursionError) as exc:
        # not reached by any known input (the fuzz test in tests/core looks for them);
        # a message still beats a traceback
        raise CaseError(f"cannot validate this case ({type(exc).__name__}: {exc}); please report it",
                        file=file) from None


def _case(data, marks, file, registry) -> Case:
    broken: list[str] = []
    plugin_sections = case_schema.plugin_sections(registry, broken)
    ctx = _Ctx(file, marks, [s for s in plugin_sections if s.path not in CORE_PATHS], broken)
    top = case_schema.top_keys(registry)
    if not isinstance(data, dict):
        raise CaseError("a case file is a YAML mapping with keys " + ", ".join(top), file=file, line=1)
    ctx.known(data, top, "")
    schema = data.get("schema", SCHEMA)
    if isinstance(schema, bool) or schema != SCHEMA:  # true == 1 in Python
        ctx.fail(data, "schema", "schema", f"unsupported schema {schema!r} (supported: {SCHEMA})")
    name = str(data.get("name") or (Path(file).stem if file else "case"))
    inputs: dict[str, float] = {}

    # --- model -------------------------------------------------------------------
    model = ctx.mapping(data, "model", "model")
    ctx.known(model, ctx.allowed(MODEL), "model")
    dims = model.get("dimensions", 2)
    if dims not in (2, 3):
        ctx.fail(model, "dimensions", "model.dimensions", f"expected 2 or 3, got {dims!r}")
    forces_raw = model.get("forces", [{"use": "point-mass", "body": "sun"}])
    if not isinstance(forces_raw, list) or not forces_raw:
        ctx.fail(model, "forces", "model.forces", "expected a list of 'use:' blocks")
    forces = tuple(ctx.use(forces_raw, i, f"model.forces[{i + 1}]", "forces", registry)
                   for i in range(len(forces_raw)))
    # the central body: the force plugin that declares itself central (point-mass)
    central = [f for f in forces if getattr(registry.get("forces", f.name), "central", False)]
    if len(central) != 1:
        ctx.fail(model, "forces", "model.forces",
                 "exactly one central-body force (point-mass) is needed")
    central_body = central[0].options["body"]
    # every float option of a force term is an input quantity, forces.<plugin>.<option>: level 1,
    # level 2 and sweeps can vary it (the engine reads it from the inputs at each flight)
    for i, (use, label) in enumerate(zip(forces, force_labels(forces))):
        cls = registry.get("forces", use.name)
        try:  # the values the plugin resolves (point-mass: mu from its body)
            plugin = cls(**use.options)
        except Exception as exc:  # noqa: BLE001 - a plugin's own check of its options
            ctx.fail(forces_raw, i, f"model.forces[{i + 1}]", f"the {use.name} plugin refuses its options: {exc}")
        for opt in getattr(cls, "options", ()):
            value = getattr(plugin, opt.name, use.options.get(opt.name))
            if opt.type is float and isinstance(value, (int, float)) and not isinstance(value, bool):
                key = f"{label}.{opt.name}"
                inputs[key] = float(value)
                # catalogued from this case's registry, so that a plugin given to the loader
                # directly (not installed) has its options known to reports and runners too
                Q.register(Q.get(key, registry))
    # the accurate compiled RK8(7) unless the case asks for NBODY's RK4
    integrator = ctx.use(model, "integrator", "model.integrator", "integrators", registry,
                         default={"use": "dp87"})
    formulation = ctx.use(model, "formulation", "model.formulation", "formulations", registry,
                          default={"use": "cowell"})
    ephemeris, epoch = _solar_system(ctx, data, model, forces, registry, inputs)
    adjoints = model.get("adjoints", "full")
    if adjoints not in ("full", "nbody"):
        ctx.fail(model, "adjoints", "model.adjoints",
                 f"expected full (the adjoints of every force term) or nbody (NBODY's reduced set without "
                 f"the Earth and air terms, l. 462), got {adjoints!r}")

    # --- vehicle -------------------------------------------------------------------
    vehicle = ctx.mapping(data, "vehicle", "vehicle", required=True)
    ctx.known(vehicle, ctx.allowed(VEHICLE), "vehicle")
    launch.vehicle_factors(ctx, vehicle, inputs)
    electric = electric_sections.sections(ctx, vehicle, inputs)
    mach_tables = launch.mach_tables(ctx, vehicle)
    stages_raw = vehicle.get("stages")
    if not isinstance(stages_raw, list) or not stages_raw:
        ctx.fail(vehicle, "stages", "vehicle.stages", "expected a list of at least one stage")
    if len(stages_raw) > 10:
        ctx.fail(vehicle, "stages", "vehicle.stages", f"at most 10 stages (NBODY), got {len(stages_raw)}")
    stages = []
    elapsed = 0.0
    for i, st in enumerate(stages_raw, start=1):
        sp = f"vehicle.stages[{i}]"
        if not isinstance(st, dict):
            ctx.fail(stages_raw, i - 1, sp, f"expected a mapping, got {st!r}")
        ctx.known(st, ctx.allowed(STAGE), sp)
        if "duration" in st and "end_time" in st:
            ctx.fail(st, "end_time", f"{sp}.end_time", "give duration or end_time, not both")
        if "end_time" in st:  # NBODY's negative TB: cumulative time of stages 1..i
            end = ctx.key(STAGE.key("end_time"), st, f"{sp}.end_time", low=elapsed, strict_low=True)
            duration = end - elapsed
        else:
            if st.get("duration") is None:
                ctx.fail(st, "duration" if "duration" in st else None, f"{sp}.duration",
                         "every stage needs a flight time: duration (TB > 0) or end_time "
                         "(TB < 0, the total time of stages 1 to i; l. 1301-1302)")
            duration = ctx.key(STAGE.key("duration"), st, f"{sp}.duration", required=True)
        elapsed += duration
        inputs[f"stage[{i}].duration"] = duration
        given = electric_sections.thrust_inputs(ctx, st, sp, i, electric)
        mass = ctx.key(STAGE.key("mass"), st, f"{sp}.mass", required=(i == 1 and given != ["power"]))
        if mass is not None:
            inputs[f"stage[{i}].mass"] = mass
        steering = ctx.key(STAGE.key("steering"), st, f"{sp}.steering", default="optimal" if given else "none")
        thrust_input = given[0] if given else "none"
        if steering != "none" and thrust_input == "none":
            ctx.fail(st, "steering", f"{sp}.steering",
                     "a thrusting stage needs thrust_to_weight or flow_rate")
        if thrust_input != "none":
            isp = ctx.key(STAGE.key("isp"), st, f"{sp}.isp", required=True)
            inputs[f"stage[{i}].isp"] = isp
            if thrust_input != "power":  # the power is vehicle.electric.power
                inputs[f"stage[{i}].{thrust_input}"] = ctx.key(STAGE.key(thrust_input), st,
                                                               f"{sp}.{thrust_input}")
        else:
            inputs[f"stage[{i}].isp"] = ctx.key(STAGE.key("isp"), st, f"{sp}.isp", default=1.0)
        for k in ("right_ascension", "declination"):
            if k in st and steering != "inertial":
                ctx.fail(st, k, f"{sp}.{k}", f"{k} sets an inertially fixed thrust direction: it needs "
                         f"steering: inertial, got steering {steering!r}")
            if steering == "inertial":
                inputs[f"stage[{i}].{k}"] = ctx.key(STAGE.key(k), st, f"{sp}.{k}")
        mass_input = launch.stage_extras(ctx, st, sp, i, inputs)
        alpha_table, fixed_angles = thrust_program.stage_program(ctx, st, sp, steering, dims)
        stages.append(StageSpec(
            index=i, thrust_input=thrust_input, mass_input=mass_input,
            steering=steering, **{k: ctx.key(STAGE.key(k), st, f"{sp}.{k}")
                                  for k in ("coast", "alpha", "beta", "alpha_reference", "step")},
            alpha_table=alpha_table, fixed_angles=fixed_angles))

    # --- initial state ---------------------------------------------------------------
    init = ctx.mapping(data, "initial_state", "initial_state", required=True)
    ctx.known(init, ctx.allowed(INITIAL_STATE), "initial_state")
    forms = [k for k in ("earth_fixed", "ephemeris", "elements") if k in init]
    if len(forms) > 1 or (forms and ("position" in init or "velocity" in init)):
        ctx.fail(init, forms[-1], f"initial_state.{forms[-1]}", "give one form of the initial state: position and "
                 "velocity, elements, earth_fixed or ephemeris")
    initial_form = {"earth_fixed": "earth-fixed", "ephemeris": "ephemeris", "elements": "elements"}.get(
        forms[0] if forms else "", "cartesian")
    departure_body = ""
    if initial_form == "elements":  # MODEI = -1 or 1 (l. 1375-1383, sketch (g))
        el, _ = ctx.section(ELEMENTS, init, inputs)
        if dims == 2 and inputs["elements.inclination"] != 0.0:
            ctx.fail(el, "inclination", "initial_state.elements.inclination",
                     "a 2-dimensional case keeps i = 0 (model.dimensions: 2)")
    elif initial_form == "ephemeris":
        if "position" in init or "velocity" in init or "earth_fixed" in init:
            ctx.fail(init, "ephemeris", "initial_state.ephemeris",
                     "give ephemeris (EPHEM = T) or position and velocity or earth_fixed, not two of them")
        departure_body = _ephemeris_body(ctx, init, "ephemeris", "initial_state.ephemeris", ephemeris,
                                         central_body, registry, epoch)
        raw = init["ephemeris"] if isinstance(init["ephemeris"], dict) else {}
        for key in ("distance", "speed"):
            k = EPHEMERIS_START.key(key)
            inputs[k.quantity] = ctx.key(k, raw, f"initial_state.ephemeris.{key}")
    elif initial_form == "earth-fixed":
        if "position" in init or "velocity" in init:
            ctx.fail(init, "earth_fixed", "initial_state.earth_fixed",
                     "give position and velocity or earth_fixed, not both")
        launch.earth_fixed(ctx, init, dims, central_body, inputs)
    else:
        pos, vel = (ctx.vector(init, k, f"initial_state.{k}", INITIAL_STATE.key(k).unit, dims)
                    for k in ("position", "velocity"))
        if pos is None or vel is None:
            ctx.fail(init, None, "initial_state", "needs position and velocity (Cartesian, l. 1372-1373) "
                     "or earth_fixed (l. 1385-1400)")
        if sum(x * x for x in pos) == 0.0:
            ctx.fail(init, "position", "initial_state.position", "the position must not be the body centre")
        for ax, x, vx in zip("xyz", pos, vel):
            inputs[f"initial.{ax}"] = x
            inputs[f"initial.v{ax}"] = vx
    if initial_form == "earth-fixed" and inputs["earth_fixed.vertical_rise"] > 0.0:
        if stages[0].thrust_input == "none":
            ctx.fail(init["earth_fixed"], "vertical_rise", "initial_state.earth_fixed.vertical_rise",
                     "the vertical rise needs a thrusting first stage (thrust_to_weight or flow_rate)")
        if inputs["earth_fixed.vertical_rise"] >= inputs["stage[1].duration"]:
            ctx.fail(init["earth_fixed"], "vertical_rise", "initial_state.earth_fixed.vertical_rise",
                     f"expected a value below the first stage's duration "
                     f"({inputs['stage[1].duration']:g} s), got {init['earth_fixed']['vertical_rise']!r}")

    # --- costates ------------------------------------------------------------------
    direct_keys, alt_keys = COSTATES.alternatives[0]
    optimal = any(s.steering == "optimal" for s in stages)
    auto = data.get("costates") == "auto"
    if auto:
        cost, form = _auto_costates(ctx, data, stages, alt_keys)
    else:
        if isinstance(data.get("costates"), str):
            ctx.fail(data, "costates", "costates", f"expected a mapping (lambda_v, lambda_r, lambda_m, or "
                     f"psi0, psi_dot0, kappa0, kappa_dot0, lambda0) or auto, got {data['costates']!r}")
        cost = ctx.mapping(data, "costates", "costates")
        ctx.known(cost, ctx.allowed(COSTATES), "costates")
        form = "alternative" if any(k in cost for k in alt_keys) else "direct"
    if any(k in cost for k in alt_keys) and any(k in cost for k in direct_keys):
        ctx.fail(cost, None, "costates", "give either lambda_v/lambda_r/lambda_m (LAMDA) or the "
                 "alternative set psi0, psi_dot0, kappa0, kappa_dot0, lambda0 (eqs. 74-79), not both")
    if optimal and not cost and not auto:
        ctx.fail(data, None, "costates", "optimal steering needs initial costates: lambda_v, lambda_r, "
                 "lambda_m, or psi0, psi_dot0, kappa0, kappa_dot0, lambda0")
    if form == "direct":
        for key in ("lambda_v", "lambda_r"):
            k = COSTATES.key(key)
            vec = ctx.vector(cost, key, f"costates.{key}", k.unit, dims) or [0.0, 0.0, 0.0]
            for ax, x in zip("xyz", vec):
                inputs[k.quantity.format(x=ax)] = x
        inputs["costate.lambda_m"] = ctx.key(COSTATES.key("lambda_m"), cost, "costates.lambda_m")
        if optimal and all(inputs[f"costate.lambda_v.{a}"] == 0.0 for a in "xyz") and not auto:
            ctx.fail(cost, "lambda_v", "costates.lambda_v", "the primer vector must not be zero")
    else:
        if dims != 2:
            ctx.fail(cost, None, "costates", "the alternative set psi0... is for 2-dimensional cases (l. 1431)")
        for key in alt_keys:  # lambda0 > 0: the scale of the primer, eq. (79)
            inputs[key] = ctx.key(COSTATES.key(key), cost, f"costates.{key}")

    # --- events ---------------------------------------------------------------------
    events = []
    ev_raw = data.get("events", [])
    if not isinstance(ev_raw, list):
        ctx.fail(data, "events", "events", "expected a list of events")
    for i, ev in enumerate(ev_raw, start=1):
        ep = f"events[{i}]"
        if not isinstance(ev, dict):
            ctx.fail(ev_raw, i - 1, ep, "expected a mapping")
        ctx.known(ev, ctx.allowed(EVENT), ep)
        qn = _state_quantity(ctx, ev, "quantity", f"{ep}.quantity")
        q = Q.get(qn)
        target = ctx.number(ev, "equals", f"{ep}.equals", q.unit, required=True)
        action = ctx.key(EVENT.key("action"), ev, f"{ep}.action")
        armed_q, armed_v = None, 0.0
        if "armed_when" in ev:
            arm = ctx.mapping(ev, "armed_when", f"{ep}.armed_when")
            ctx.known(arm, ctx.allowed(ARMED), f"{ep}.armed_when")
            armed_q = _state_quantity(ctx, arm, "quantity", f"{ep}.armed_when.quantity")
            armed_v = ctx.number(arm, "above", f"{ep}.armed_when.above", Q.get(armed_q).unit, required=True)
        events.append(EventSpec(qn, target, action, ctx.key(EVENT.key("once"), ev, f"{ep}.once"),
                                armed_q, armed_v, marks.line(ev_raw, i - 1)))

    # --- sections declared by plugins (their inputs before the levels that may set them) ---
    extra = _plugin_sections(ctx, data, inputs, registry)

    # --- level 1 --------------------------------------------------------------------
    level1 = None
    if "level1" in data:
        level1 = _level1(ctx, data, dims, stages, form, registry, electric,
                         (ephemeris, central_body, epoch), auto)

    # --- level 2 and sweeps -----------------------------------------------------------
    level2 = _level2(ctx, data, inputs, level1, registry) if "level2" in data else None
    sweep = _sweep(ctx, data, inputs, level1, level2) if "sweep" in data else None

    # --- output ---------------------------------------------------------------------
    out = ctx.mapping(data, "output", "output")
    ctx.known(out, ctx.allowed(OUTPUT), "output")
    if "steps" in out and "interval" in out:
        ctx.fail(out, "interval", "output.interval", "enter only one of steps, interval (NBODY l. 1465)")
    steps = out.get("steps", 0)
    if isinstance(steps, bool) or not isinstance(steps, int) or not 0 <= steps <= INT_LIMIT:
        ctx.fail(out, "steps", "output.steps", f"expected a whole number >= 0{_at_most(steps)}, got {steps!r}")
    interval = ctx.key(OUTPUT.key("interval"), out, "output.interval")
    exports = _exports(ctx, out, registry)

    case = Case(name=name, description=str(data.get("description", "")).strip(), file=file,
                dimensions=dims, central_body=central_body, forces=forces, integrator=integrator,
                formulation=formulation, adjoints=adjoints,
                stages=tuple(stages), inputs=MappingProxyType(inputs), costates=CostatesSpec(form),
                events=tuple(events), level1=level1, level2=level2, sweep=sweep,
                output=OutputSpec(steps, interval, exports),
                reference=str(data.get("reference", "")), raw=MappingProxyType(data),
                initial=InitialSpec(initial_form, departure_body),
                vehicle=VehicleSpec(electric, mach_tables), ephemeris=ephemeris,
                sections=MappingProxyType({k: MappingProxyType(v) for k, v in extra.items()}))
    # a formulation that flies only some cases says why it cannot fly this one (averaging
    # and multiconic: one coasting stage, their own force model), located at its block
    check = getattr(registry.get("formulations", formulation.name), "check_case", None)
    problem = check(case) if check is not None else None
    if problem:
        ctx.fail(model, "formulation", "model.formulation", problem)
    return _with_mode(ctx, data, case, registry)


# the built-in modes by the structure of the case, outermost first (Case.structure)
BUILTIN_MODES = ("sweep", "level2", "level1", "trajectory")


def _with_mode(ctx, data, case, registry) -> Case:
    """The analysis mode: ``mode:`` names it (it must apply to the case), or the first mode
    plugin besides the built-in ones whose ``applies(case)`` holds, or the built-in mode
    of the case's structure. A plugin that fails to load or raises in ``applies`` is
    passed over here; ``workbench plugins`` reports it."""
    name = data.get("mode")
    if name is None:
        for other in registry.names("modes"):
            if other in BUILTIN_MODES:
                continue
            try:
                applies = registry.get("modes", other)().applies(case)
            except Exception:  # noqa: BLE001 - a broken plugin never stops a case from loading
                continue
            if applies:
                return replace(case, mode_name=other)
        return case
    if not isinstance(name, str) or name not in registry.names("modes"):
        ctx.fail(data, "mode", "mode", f"expected an installed analysis mode ({', '.join(registry.names('modes'))}), "
                 f"got {name!r}")
    try:
        mode = registry.get("modes", name)()
        applies = mode.applies(case)
    except WorkbenchError:
        raise
    except Exception as exc:  # noqa: BLE001 - the plugin's own fault, named
        ctx.fail(data, "mode", "mode", f"the {name} mode plugin cannot check this case: {type(exc).__name__}: {exc}")
    if not applies:
        needs = getattr(mode, "section", None)
        hint = f" (it needs the {needs.path} section)" if isinstance(needs, Section) else \
            f" (this case's structure is {case.structure})"
        ctx.fail(data, "mode", "mode", f"the {name} mode does not apply to this case{hint}")
    return replace(case, mode_name=name)


def _exports(ctx, out, registry) -> tuple:
    """``output.export``: ``{use: <exporter>, file: PATH, ...options}`` blocks, the file
    relative to the case's folder (an exporters plugin writes it after the run)."""
    raw = out.get("export", [])
    if not isinstance(raw, list):
        ctx.fail(out, "export", "output.export", f"expected a list of {{use: <exporter>, file: PATH}} blocks, "
                 f"got {raw!r}")
    specs = []
    for i, block in enumerate(raw):
        p = f"output.export[{i + 1}]"
        use = ctx.use(raw, i, p, "exporters", registry, extra=("file",))
        file = block.get("file") if isinstance(block, dict) else None
        if not isinstance(file, str) or not file.strip():
            ctx.fail(block if isinstance(block, dict) else raw, "file" if isinstance(block, dict) and "file" in block
                     else None, f"{p}.file", f"expected the path of the file to write (relative to the case's "
                     f"folder), got {file!r}")
        specs.append(ExportSpec(use, file, ctx.marks.line(raw, i)))
    return tuple(specs)


def _holders(data, parent: str) -> list[tuple[dict, str, int | None]]:
    """The mappings at a section path (``vehicle``, ``vehicle.stages[i]``: one per stage),
    each with its key path as messages print it and the item number of the last list."""
    out: list[tuple[dict, str, int | None]] = [(data, "", None)]
    for part in parent.split(".") if parent else ():
        name, many = (part[:-3], True) if part.endswith("[i]") else (part, False)
        found = []
        for holder, where, index in out:
            value = holder.get(name)
            key = f"{where}.{name}" if where else name
            if many and isinstance(value, list):
                found += [(v, f"{key}[{i}]", i) for i, v in enumerate(value, start=1) if isinstance(v, dict)]
            elif not many and isinstance(value, dict):
                found.append((value, key, index))
        out = found
    return out


def _plugin_sections(ctx, data, inputs, registry) -> dict:
    """The values of the sections plugins declare (``Case.sections`` by key path, e.g.
    ``shadow`` or ``vehicle.stages[2].sail``), read from their declarations; a key's
    quantity ``stage[i].x`` is the stage's own."""
    out = {}
    for parent, secs in ctx.nested.items():
        for holder, where, index in _holders(data, parent):
            for sec in secs:
                if sec.name not in holder:
                    continue
                path = f"{where}.{sec.name}" if where else sec.name
                if index is not None:
                    sec = replace(sec, keys=tuple(replace(k, quantity=k.quantity.replace("[i]", f"[{index}]"))
                                                  for k in sec.keys))
                mapping = ctx.mapping(holder, sec.name, path)
                out[path] = case_schema.read_generic(ctx, sec, mapping, path, inputs, registry)
                for k in sec.keys:
                    if k.quantity and k.quantity in inputs:
                        Q.register(Q.Quantity(k.quantity, "input", si_unit_of(k.unit or "1"), k.unit or "1",
                                              k.doc or f"{path}.{k.name} ({sec.owner})"))
    return out


def _solar_system(ctx, data, model, forces, registry, inputs):
    """``epoch`` (the input ``epoch``, TDB s past J2000) and ``model.ephemeris`` (jpl-de in the
    ecliptic of J2000 by default wherever a case has an epoch, an n-body force or an EPHEM
    start or arrival)."""
    from .. import epochs

    epoch = None
    if "epoch" in data:
        raw = data["epoch"]

        def where(key, message):
            container = raw if isinstance(raw, dict) and key is not None else data
            ctx.fail(container, key if key is not None and isinstance(raw, dict) else "epoch",
                     f"epoch.{key}" if key is not None and isinstance(raw, dict) else "epoch", message)

        epoch = epochs.from_case(raw, where)
        inputs["epoch"] = epoch
    needs = (epoch is not None or any(f.name == "n-body" for f in forces)
             or "ephemeris" in ctx.mapping(data, "initial_state", "initial_state")
             or "arrival" in ctx.mapping(data, "level1", "level1"))
    ephemeris = ctx.use(model, "ephemeris", "model.ephemeris", "ephemerides", registry,
                        default={"use": "jpl-de"} if needs else None)
    for i, f in enumerate(forces):
        if f.name != "n-body":
            continue
        if epoch is None:
            ctx.fail(model["forces"], i, f"model.forces[{i + 1}]", "n-body perturbations need the departure epoch: "
                     "add epoch: (an ISO date, or julian_day and fraction as NBODY's DTOFFJ, TOFFT)")
        known = registry.get("ephemerides", ephemeris.name).bodies
        central = [g.options.get("body") for g in forces if g.name == "point-mass"]
        missing = [b for b in tuple(f.options["bodies"]) + tuple(central) if b not in known]
        if missing:
            ctx.fail(model["forces"][i], "bodies", f"model.forces[{i + 1}].bodies", f"the {ephemeris.name} ephemeris "
                     f"has no {', '.join(missing)} (its bodies: {', '.join(known)})")
    return ephemeris, epoch


def _ephemeris_body(ctx, mapping, key, path, ephemeris, central, registry, epoch):
    """A body of the case's ephemeris (EPHEM's departure or arrival planet), not the centre."""
    name = mapping.get(key)
    if isinstance(name, dict):
        ctx.known(name, ctx.allowed(EPHEMERIS_START), path)
        mapping, key, path, name = name, "body", f"{path}.body", name.get("body")
    cls = registry.get("ephemerides", ephemeris.name)
    if not isinstance(name, str) or name not in cls.bodies:
        ctx.fail(mapping, key, path, f"expected a body of the {ephemeris.name} ephemeris "
                 f"({', '.join(cls.bodies)}), got {name!r}")
    if name == central:
        ctx.fail(mapping, key, path, f"{name} is the central body (model.forces point-mass): "
                 "the state about itself is zero")
    if epoch is None:
        ctx.fail(mapping, key, path, "an ephemeris state needs the departure epoch: add epoch: (an ISO date, "
                 "or julian_day and fraction as NBODY's DTOFFJ, TOFFT)")
    return name


def _state_quantity(ctx, mapping, key, path):
    name = mapping.get(key)
    try:
        q = Q.get(str(name))
    except KeyError:
        q = None
    if q is None or q.kind != "state":
        ctx.fail(mapping, key, path, f"unknown trajectory quantity {name!r} (valid: {Q.suggest('state')})")
    return q.name



# the flyby condition (Lambda/lambda_m)_a = 0 of eq. (69) is the default target (l. 667)
PRESET_DEFAULT_TARGETS = {"primer_over_lambda_m.x": 0.0, "primer_over_lambda_m.y": 0.0,
                          "primer_over_lambda_m.z": 0.0}


def preset_fill(nopt: int, dims: int) -> tuple[list[str], list[str]]:
    """(vary, match) that NOPT 1-5 fill automatically (Table IV, l. 653-669); empty lists
    for 0, 6 and 7. The NBODY deck importer reads the order of DESIRE from here."""
    axes = "xy" if dims == 2 else "xyz"
    lam = ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x", "costate.lambda_r.y"]
    fill = {
        1: ([f"costate.lambda_v.{a}" for a in axes] + [f"costate.lambda_r.{a}" for a in axes],
            [f"v{a}" for a in axes] + list(axes)),
        2: (lam, ["r", "v", "gamma", "theta"]),
        3: (lam[:3], ["r", "v", "gamma"]),  # optimum-angle rendezvous: lambda_5 from eq. (68a)
        4: (lam, ["r", "primer_over_lambda_m.x", "primer_over_lambda_m.y", "theta"]),  # flyby, (64), (67), (69)
        5: (lam[:3], ["r", "primer_over_lambda_m.x", "primer_over_lambda_m.y"]),  # optimum-angle flyby
    }
    if dims == 3:  # beyond Table IV (2-D only): the same end conditions with the plane's (89), (90) in 3-D
        six = fill[1][0]
        fill.update({
            2: (six, ["r", "v", "gamma", "theta", "z", "vz"]),  # polar rendezvous, out of plane z, vz
            3: (lam[:3], ["r", "v", "gamma"]),  # eq. (68b) fixes lambda_3, lambda_5, lambda_6
            4: (six, ["r", "primer_over_lambda_m.x", "primer_over_lambda_m.y", "primer_over_lambda_m.z", "theta",
                      "z"]),  # flyby: (Lambda/lambda_m)_a = 0 in 3-D, eq. (90)
        })
    vary, match = fill.get(abs(nopt), ([], []))
    return list(vary), list(match)


def _auto_costates(ctx, data, stages, alt_keys) -> tuple[dict, str]:
    """``costates: auto``: no costate input; level 1 finds them (``level1.start``). Their form
    follows level1.vary (the alternative set if it names psi0, ...), the placeholders are
    replaced by the starts. The costates must start at departure with a boundary-value
    problem to find them."""
    l1 = data.get("level1")
    if not isinstance(l1, dict):
        ctx.fail(data, "costates", "costates", "auto needs a level-1 problem (a level1 section): the costates "
                 "are found by solving it")
    first = next((s for s in stages if s.steering == "optimal"), None)
    if first is None:
        ctx.fail(data, "costates", "costates", "auto is for optimal steering (a stage with steering: optimal)")
    nbvp = l1.get("nbvp", first.index)
    if first.index != 1 or nbvp != 1:
        ctx.fail(data, "costates", "costates", f"auto needs the costates to start at departure (stage 1 optimally "
                 f"steered, level1.nbvp 1); here they start at stage {nbvp if first.index == 1 else first.index}")
    vary = l1.get("vary") if isinstance(l1.get("vary"), list) else []
    if any(str(v) in alt_keys for v in vary):
        return {"lambda0": 1.0}, "alternative"
    return {"lambda_v": [1.0, 0.0, 0.0]}, "direct"



def _start(ctx, l1, auto, stages, registry) -> "StartSpec | None":
    """``level1.start`` (with ``costates: auto``): method, samples, seed, workers, smoothing, epsilon."""
    if "start" not in l1:
        if not auto:
            return None
        solver = ctx.use({}, "solver", "level1.start.solver", "solvers", registry, default={"use": DEFAULT_SOLVER})
        return StartSpec(solver=solver, line=ctx.marks.line(l1, None))
    if not auto:
        ctx.fail(l1, "start", "level1.start", "needs costates: auto (the starts replace given costates)")
    st = ctx.mapping(l1, "start", "level1.start")
    ctx.known(st, ctx.allowed(START), "level1.start")
    method, samples, seed, workers, smoothing, epsilon = (ctx.key(START.key(k), st, f"level1.start.{k}") for k in (
        "method", "samples", "seed", "workers", "smoothing", "epsilon"))
    epsilon_start = ctx.key(START.key("epsilon_start"), st, "level1.start.epsilon_start", low=epsilon,
                            strict_low=True, default=max(1.0, 10.0 * epsilon))
    criterion = ctx.key(START.key("criterion"), st, "level1.start.criterion")
    maximize = ctx.key(START.key("maximize"), st, "level1.start.maximize")
    solver = ctx.use(st, "solver", "level1.start.solver", "solvers", registry, default={"use": DEFAULT_SOLVER})
    thrust_start = ctx.key(START.key("thrust_start"), st, "level1.start.thrust_start")
    draw = ctx.key(START.key("draw"), st, "level1.start.draw")
    if method != "multistart" and not any(s.steering == "optimal" and s.coast for s in stages):
        ctx.fail(st, "method", "level1.start.method", f"{method} smooths the engine switches, and no optimally "
                 "steered stage has coast arcs (coast: true); use multistart")
    return StartSpec(method, samples, seed, workers, smoothing, epsilon, epsilon_start, criterion, maximize, solver,
                     ctx.marks.line(l1, "start"), thrust_start, draw)


def _level1(ctx, data, dims, stages, form, registry, electric=None, solar=(None, "sun", None),
            auto=False) -> Level1Spec:
    l1 = ctx.mapping(data, "level1", "level1")
    ctx.known(l1, ctx.allowed(LEVEL1), "level1")
    if "preset" in l1 and "nopt" in l1:
        ctx.fail(l1, "nopt", "level1.nopt", "give preset or nopt, not both")
    if "nopt" in l1:
        nopt = l1["nopt"]
        if isinstance(nopt, bool) or not isinstance(nopt, int) or abs(nopt) > 7:
            ctx.fail(l1, "nopt", "level1.nopt", f"expected an integer -7..7 (Table IV), got {nopt!r}")
    else:
        preset = l1.get("preset", "free")
        if not isinstance(preset, str) or preset not in PRESETS:
            ctx.fail(l1, "preset", "level1.preset", f"expected one of {', '.join(PRESETS)}, got {preset!r}")
        nopt = PRESETS[preset]
    forced_fd = nopt < 0
    nopt = abs(nopt)
    if nopt not in SUPPORTED_PRESETS:
        ctx.fail(l1, "nopt" if "nopt" in l1 else "preset", "level1.nopt",
                 f"NOPT {nopt} is not available yet (available: {', '.join(map(str, SUPPORTED_PRESETS))})")
    if nopt == 5 and dims != 2:  # (68b) fixes three costates: three unknowns for the four flyby conditions
        ctx.fail(l1, "preset", "level1.preset", "NOPT 5 is for 2-dimensional cases (Table IV); in 3-D use NOPT 4, "
                 "or NOPT 7 with your own end conditions")
    first = next((s for s in stages if s.steering == "optimal"), stages[0])  # NBVP (l. 1500)
    nbvp = None
    if "nbvp" in l1:
        nbvp = _whole(ctx, l1, "nbvp", "level1.nbvp", 1)
        if nbvp > len(stages) or stages[nbvp - 1].steering != "optimal":
            ctx.fail(l1, "nbvp", "level1.nbvp", f"expected the number of an optimally steered stage (the "
                     f"costates start there; optimal: {', '.join(str(x.index) for x in stages if x.steering == 'optimal') or 'none'}), "
                     f"got {nbvp!r}")
        first = stages[nbvp - 1]
    if nopt in range(1, 6) and electric is not None and electric.power_input:
        ctx.fail(l1, "nopt" if "nopt" in l1 else "preset", "level1.nopt", f"the power input "
                 f"(vehicle.electric.power) allows NOPT 0, 6 or 7 only (l. 1307), got NOPT {nopt}")
    match_raw = l1.get("match", {})
    if not isinstance(match_raw, dict):
        ctx.fail(l1, "match", "level1.match", "expected a mapping quantity: target")
    vary_auto, match_auto = preset_fill(nopt, dims)
    arrival = _arrival(ctx, l1, dims, match_raw, *solar, registry) if "arrival" in l1 else None
    if arrival is not None:  # EPHEM: the targets come from the ephemeris (l. 1503)
        match_auto = match_auto + [q for q in arrival.quantities if q not in match_auto]
    if vary_auto and not first.coast:
        # all-propulsion (COAST=F): the initial flow rate or T/W replaces lambda_1 (Table IV note b)
        vary_auto[0] = f"stage[{first.index}].{first.thrust_input}"
    vary = list(vary_auto)
    extra = l1.get("vary", [])
    if not isinstance(extra, list):
        ctx.fail(l1, "vary", "level1.vary", "expected a list of input quantity names")
    for i, name in enumerate(extra):
        try:
            q = Q.get(str(name))
        except KeyError:
            q = None
        if q is None or q.kind != "input":
            ctx.fail(extra, i, f"level1.vary[{i + 1}]",
                     f"unknown input quantity {name!r} (valid: {Q.suggest('input')}, stage[i].*)")
        if q.name in vary:
            ctx.fail(extra, i, f"level1.vary[{i + 1}]", f"{q.name!r} is varied twice")
        vary.append(q.name)
    for name in match_auto:
        if arrival is not None and name in arrival.quantities:
            continue
        if name not in match_raw and name not in PRESET_DEFAULT_TARGETS:
            ctx.fail(l1, "match", "level1.match",
                     f"preset NOPT {nopt} needs a target for {name!r} (targets: {', '.join(match_auto)})")
    matches = []
    order = match_auto + [k for k in match_raw if Q.canonical(str(k)) not in match_auto]
    for key in order:
        if arrival is not None and key in arrival.quantities:  # filled from the ephemeris per flight
            matches.append(MatchSpec(key, 0.0, None, arrival.line))
            continue
        if key not in match_raw:  # a preset's default target
            matches.append(MatchSpec(key, PRESET_DEFAULT_TARGETS[key], None, ctx.marks.line(l1, "match")))
            continue
        try:
            q = Q.get(str(key))
        except KeyError:
            q = None
        if q is None or q.kind == "input":
            ctx.fail(match_raw, key, f"level1.match.{key}",
                     f"unknown output quantity {key!r} (valid: {Q.suggest('state')}, "
                     f"{Q.suggest('vehicle')})")
        spec = match_raw[key]
        mp = f"level1.match.{key}"
        if isinstance(spec, dict):
            ctx.known(spec, ("target", "weight"), mp)
            target = ctx.number(spec, "target", f"{mp}.target", q.unit, required=True)
            weight = ctx.number(spec, "weight", f"{mp}.weight", q.unit, low=0.0, strict_low=True)
        else:
            target = ctx.number(match_raw, key, mp, q.unit, required=True)
            weight = None
        matches.append(MatchSpec(q.name, target, weight, ctx.marks.line(match_raw, key)))
    optimize = _optimize(ctx, l1, stages, electric, vary, matches)
    if len(vary) != len(matches):
        ctx.fail(l1, None, "level1", f"{len(vary)} varied quantities ({', '.join(vary)}) but "
                 f"{len(matches)} targets ({', '.join(m.quantity for m in matches)}): they must be equal")
    if len(vary) > 10:
        ctx.fail(l1, "vary", "level1.vary", f"at most 10 variables (NBODY l. 649), got {len(vary)}")
    # NBODY had integrated partials for NOPT 1-5 only (l. 710); here the transversality
    # conditions of level1.optimize get them too (through the vehicle model's end values)
    partials = ctx.key(LEVEL1.key("partials"), l1, "level1.partials",
                       default="finite-difference" if forced_fd else "auto")
    solver = ctx.use(l1, "solver", "level1.solver", "solvers", registry, default={"use": DEFAULT_SOLVER})
    maxnum = l1.get("maxnum", 500)
    if isinstance(maxnum, bool) or not isinstance(maxnum, int) or not 1 <= maxnum <= INT_LIMIT:
        ctx.fail(l1, "maxnum", "level1.maxnum", f"expected a whole number >= 1{_at_most(maxnum)}, got {maxnum!r}")
    return Level1Spec(
        preset=nopt, vary=tuple(vary), match=tuple(matches),
        **{k: ctx.key(LEVEL1.key(k), l1, f"level1.{k}") for k in ("tolerance", "erstar", "perturbation",
                                                                   "search_step")},
        maxnum=maxnum, partials=partials,
        solver=solver, nbvp=nbvp, optimize=optimize, arrival=arrival,
        start=_start(ctx, l1, auto, stages, registry))




def _arrival(ctx, l1, dims, match_raw, ephemeris, central, epoch, registry) -> ArrivalSpec:
    """``level1.arrival: {body, targets}`` (EPHEM = T, l. 1402-1408, 1503): the arrival body's
    position (x, y, z), velocity (vx, vy, vz) or both as the level-1 targets."""
    a = ctx.mapping(l1, "arrival", "level1.arrival")
    ctx.known(a, ctx.allowed(ARRIVAL), "level1.arrival")
    body = _ephemeris_body(ctx, a, "body", "level1.arrival.body", ephemeris, central, registry, epoch)
    which = ctx.key(ARRIVAL.key("targets"), a, "level1.arrival.targets")
    axes = "xy" if dims == 2 else "xyz"
    names = ([f"v{x}" for x in axes] if which in ("velocity", "both") else []) + \
        (list(axes) if which in ("position", "both") else [])
    for n in names:
        if n in match_raw:
            ctx.fail(match_raw, n, f"level1.match.{n}", f"the target of {n} comes from the ephemeris "
                     f"(level1.arrival: {body}); remove it here")
    return ArrivalSpec(body, tuple(names), ctx.marks.line(l1, "arrival"),
                       *(ctx.key(ARRIVAL.key(k), a, f"level1.arrival.{k}") for k in ("distance", "speed")))


def _optimize(ctx, l1, stages, electric, vary, matches) -> tuple[str, ...]:
    """``level1.optimize`` (OPTC, OPTA, OPTVB1, OPTVB2; l. 1507-1512): append each (unknown,
    transversality condition = 0) pair to vary/match, in NBODY's order (isp, flow_rate,
    launch_speed, retro_speed; Example 3, l. 2311-2317); weights 1 by eq. (94)."""
    from .electric import OPTIMIZE_NBODY, OPTIMIZE_ORDER, optimize_pair

    raw = l1.get("optimize", [])
    if not raw:
        return ()
    if not isinstance(raw, list):
        ctx.fail(l1, "optimize", "level1.optimize", f"expected a list of {', '.join(OPTIMIZE_KEYS)}, got {raw!r}")
    for i, key in enumerate(raw):
        p = f"level1.optimize[{i + 1}]"
        if key not in OPTIMIZE_KEYS:
            ctx.fail(raw, i, p, f"expected one of {', '.join(OPTIMIZE_KEYS)}, got {key!r}")
        if raw.index(key) != i:
            ctx.fail(raw, i, p, f"{key!r} is given twice")
        if electric is None:
            ctx.fail(raw, i, p, "the transversality conditions (70a)-(70d) hold for the electric-spacecraft "
                     "mass model only (l. 645): add vehicle.electric")
        need = {"launch_speed": ("launch", "vehicle.launch"), "retro_speed": ("capture", "vehicle.capture")}
        if key in need and not getattr(electric, need[key][0]):
            ctx.fail(raw, i, p, f"optimizing the {key.replace('_', ' ')} ({OPTIMIZE_NBODY[key]}) needs "
                     f"{need[key][1]}")
        if stages[0].steering != "optimal" or stages[0].thrust_input == "none":
            ctx.fail(raw, i, p, "the transversality conditions need an optimally steered, thrusting stage 1")
    keys = tuple(k for k in OPTIMIZE_ORDER if k in raw)
    for key in keys:
        unknown, condition = optimize_pair(key, stages[0].thrust_input)
        if unknown in vary or condition in [m.quantity for m in matches]:
            ctx.fail(l1, "optimize", "level1.optimize", f"{unknown!r} or {condition!r} is already in "
                     f"level1.vary or level1.match; level1.optimize adds the pair ({OPTIMIZE_NBODY[key]})")
        vary.append(unknown)
        matches.append(MatchSpec(condition, 0.0, None, ctx.marks.line(l1, "optimize")))
    return keys


# --- level 2 and sweeps: quantities they set, criteria, counts ----------------------------
def _at_most(value) -> str:
    """The upper bound, said only to a whole number past it (a compiled int64 holds it)."""
    return f" and <= {INT_LIMIT}" if isinstance(value, int) and not isinstance(value, bool) and value > INT_LIMIT else ""


def _whole(ctx, mapping, key, path, default, low=1, high=None):
    value = mapping.get(key, default)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= INT_LIMIT:
        ctx.fail(mapping, key, path, f"expected a whole number >= {low}{_at_most(value)}, got {value!r}")
    if high is not None and value > high:
        ctx.fail(mapping, key, path, f"expected a whole number in [{low}, {high:g}], got {value!r}")
    return value


def _settable(ctx, container, key, path, inputs, level1, section, named_by_key=False):
    """An input quantity of this case or a level-1 target ``target.<q>`` (DESIRE): the
    quantities level 2 (IAA) and sweeps (NSWEEP, IAA) may set. The name is the value at
    ``key``, or the key itself with ``named_by_key`` (``to:``, ``grid:``, ``points:``)."""
    name = key if named_by_key else container[key] if isinstance(container, list) else container.get(key)
    try:
        q = Q.get(str(name))
    except KeyError:
        q = None
    matched = [m.quantity for m in level1.match] if level1 else []
    ok = q is not None and ((q.kind == "input" and q.name in inputs) or
                            (q.kind == "target" and q.name[len(Q.TARGET_PREFIX):] in matched))
    if not ok:
        allowed = list(inputs) + [Q.TARGET_PREFIX + m for m in matched]
        ctx.fail(container, key, path, f"{name!r} is not an input or a level-1 target of this case "
                 f"(allowed: {', '.join(allowed)})")
    if level1 is not None and q.name in level1.vary:
        ctx.fail(container, key, path, f"{q.name!r} is a level-1 variable (level1.vary); {section} cannot set it")
    return q.name


def _initial(name, inputs, level1) -> float:
    """The case's own value of a settable quantity (SI)."""
    if name.startswith(Q.TARGET_PREFIX):
        base = name[len(Q.TARGET_PREFIX):]
        return next(m.target for m in level1.match if m.quantity == base)
    return inputs[name]


def _output_quantity(ctx, mapping, key, path, default):
    name = mapping.get(key, default)
    try:
        q = Q.get(str(name))
    except KeyError:
        q = None
    if q is None or q.kind not in ("state", "vehicle"):
        ctx.fail(mapping, key, path, f"unknown output quantity {name!r} (valid: {Q.suggest('vehicle')}, "
                 f"{Q.suggest('state')})")
    return q.name


def _level2(ctx, data, inputs, level1, registry) -> Level2Spec:
    """``level2:`` (l. 1514-1522): vary (IAA, PERT2, bounds), objective (IBB), tolerance (TOL2)."""
    l2 = ctx.mapping(data, "level2", "level2")
    ctx.known(l2, ctx.allowed(LEVEL2), "level2")
    raw = l2.get("vary")
    if not isinstance(raw, list) or not raw:
        ctx.fail(l2, "vary" if "vary" in l2 else None, "level2.vary",
                 f"expected a list of quantities to optimize (IAA), e.g. [stage[1].isp], got {raw!r}")
    if len(raw) > 10:
        ctx.fail(l2, "vary", "level2.vary", f"at most 10 variables (NBODY l. 1518), got {len(raw)}")
    vary: list[Level2Variable] = []
    for i, item in enumerate(raw):
        p = f"level2.vary[{i + 1}]"
        pert, low, high = 1e-3, None, None
        if isinstance(item, dict):
            ctx.known(item, ctx.allowed(LEVEL2_VARY), p)
            name = _settable(ctx, item, "quantity", f"{p}.quantity", inputs, level1, "level 2")
            unit = Q.get(name).unit
            pert = ctx.key(LEVEL2_VARY.key("perturbation"), item, f"{p}.perturbation")
            low, high = (ctx.key(LEVEL2_VARY.key(k), item, f"{p}.{k}", unit=unit) for k in ("low", "high"))
            if pert == 0.0:
                ctx.fail(item, "perturbation", f"{p}.perturbation", "expected a non-zero fraction (PERT2), got 0")
            if low is not None and high is not None and low >= high:
                ctx.fail(item, "high", f"{p}.high",
                         f"expected a value > low ({item.get('low')!r}), got {item['high']!r}")
        else:
            name = _settable(ctx, raw, i, p, inputs, level1, "level 2")
        if name in [v.quantity for v in vary]:
            ctx.fail(raw, i, p, f"{name!r} is varied twice")
        vary.append(Level2Variable(name, pert, low, high, ctx.marks.line(raw, i)))
    tol = ctx.key(LEVEL2.key("tolerance"), l2, "level2.tolerance")
    if tol == 0.0:
        ctx.fail(l2, "tolerance", "level2.tolerance", "TOL2 must not be 0 (> 0 maximises, < 0 minimises)")
    return Level2Spec(
        vary=tuple(vary), objective=_output_quantity(ctx, l2, "objective", "level2.objective", "payload_ratio"),
        tolerance=tol, **{k: ctx.key(LEVEL2.key(k), l2, f"level2.{k}") for k in ("maxnum", "max_error",
                                                                                  "max_cutbacks", "falter_runs")},
        optimizer=ctx.use(l2, "optimizer", "level2.optimizer", "optimizers", registry,
                          default={"use": "nbody-univariate"}))


def _sweep_values(ctx, mapping, key, path, name, required=True):
    raw = mapping.get(key)
    if not isinstance(raw, list) or not raw:
        ctx.fail(mapping, key if key in mapping else None, path, f"expected a non-empty list of values of {name}, "
                 f"got {raw!r}")
    unit = Q.get(name).unit
    return tuple(ctx.number(raw, i, f"{path}[{i + 1}]", unit, required=True) for i in range(len(raw)))


def _sweep(ctx, data, inputs, level1, level2) -> SweepSpec:
    """``sweep:`` (l. 1183-1220, 1524-1544): manual, automatic, multidimensional, or a grid."""
    sw = ctx.mapping(data, "sweep", "sweep")
    scheme = sw.get("scheme")
    if not isinstance(scheme, str) or scheme not in SWEEP_KEYS:
        ctx.fail(sw, "scheme" if "scheme" in sw else None, "sweep.scheme",
                 f"expected one of {', '.join(SWEEP_KEYS)}, got {scheme!r}")
    ctx.known(sw, ctx.allowed(SWEEP, scheme), "sweep")
    if level2 is not None and scheme in ("automatic", "multidimensional"):
        ctx.fail(sw, "scheme", "sweep.scheme", f"an {scheme} sweep is for level 1 only (l. 1210, 1541); "
                 "with level 2 use scheme: manual or grid")

    def settable(container, key, path, named_by_key=True):
        return _settable(ctx, container, key, path, inputs, level1, "a sweep", named_by_key)

    parameter, print_at = "", (1.0,)
    if scheme in ("manual", "automatic"):
        if scheme == "manual" and "points" in sw:
            if "values" in sw:
                ctx.fail(sw, "values", "sweep.values", "give values (with quantity) or points, not both")
            quantities, values = _manual_points(ctx, sw, settable, inputs, level1)
            parameter = quantities[0]
            if "quantity" in sw:
                parameter = settable(sw, "quantity", "sweep.quantity", False)
                if parameter not in quantities:
                    ctx.fail(sw, "quantity", "sweep.quantity", f"the extrapolation quantity must be set by "
                             f"the points (set: {', '.join(quantities)}), got {parameter!r}")
        else:
            if "quantity" not in sw:
                ctx.fail(sw, None, "sweep.quantity", "missing the quantity to sweep (NSWEEP / IAA)")
            parameter = settable(sw, "quantity", "sweep.quantity", False)
            quantities = (parameter,)
            values = tuple((v,) for v in _sweep_values(ctx, sw, "values", "sweep.values", parameter))
    elif scheme == "multidimensional":
        to = ctx.mapping(sw, "to", "sweep.to", required=True)
        if not to or len(to) > 10:
            ctx.fail(sw, "to", "sweep.to", f"expected 1 to 10 quantities with their sought values, got {len(to)}")
        quantities = tuple(settable(to, k, f"sweep.to.{k}") for k in to)
        values = (tuple(ctx.number(to, k, f"sweep.to.{k}", Q.get(q).unit, required=True)
                        for k, q in zip(to, quantities)),)
        if "print_at" in sw:
            raw = sw["print_at"]
            if not isinstance(raw, list) or not raw:
                ctx.fail(sw, "print_at", "sweep.print_at", f"expected a list of l_s values in (0, 1], got {raw!r}")
            print_at = tuple(sorted({ctx.number(raw, i, f"sweep.print_at[{i + 1}]", "1", low=0.0, strict_low=True,
                                                high=1.0, required=True) for i in range(len(raw))} | {1.0}))
    else:  # grid
        axes = ctx.mapping(sw, "grid", "sweep.grid", required=True)
        if not axes:
            ctx.fail(sw, "grid", "sweep.grid", "expected a mapping quantity: [values]")
        quantities = tuple(settable(axes, k, f"sweep.grid.{k}") for k in axes)
        values = tuple(_sweep_values(ctx, axes, k, f"sweep.grid.{k}", q) for k, q in zip(axes, quantities))
    if len(set(quantities)) != len(quantities):
        ctx.fail(sw, None, "sweep", f"a quantity is swept twice: {', '.join(quantities)}")
    if level2 is not None and set(quantities) & {v.quantity for v in level2.vary}:
        ctx.fail(sw, None, "sweep", "a swept quantity is also a level-2 variable (level2.vary)")
    max_error = ctx.key(SWEEP.key("max_error"), sw, "sweep.max_error")
    return SweepSpec(
        scheme=scheme, quantities=quantities, values=values, parameter=parameter, print_at=print_at,
        criterion=_output_quantity(ctx, sw, "criterion", "sweep.criterion",
                                   level2.objective if level2 else "payload_ratio"),
        target_error=ctx.key(SWEEP.key("target_error"), sw, "sweep.target_error", high=max_error,
                             default=min(0.1, max_error)),
        max_error=max_error,
        **{k: ctx.key(SWEEP.key(k), sw, f"sweep.{k}") for k in ("first_step", "max_growth", "max_cutbacks",
                                                                "fit_order", "fit_points", "falter_runs",
                                                                "workers")},
        executor=_executor(ctx, sw), line=ctx.marks.line(data, "sweep"))


def _executor(ctx, sw):
    """``sweep.executor``: ``processes`` (the local pool, the default) or a Dask scheduler's
    address, where a grid's points run (:mod:`workbench.executors`)."""
    from ..executors import is_address

    value = sw.get("executor", "processes")
    if value != "processes" and not is_address(value):
        ctx.fail(sw, "executor", "sweep.executor", f"expected processes (the local pool) or a Dask scheduler "
                 f"address such as tcp://127.0.0.1:8786, got {value!r}")
    return value


def _manual_points(ctx, sw, settable, inputs, level1):
    """``points:`` a list of mappings {quantity: value}; a quantity a point leaves out keeps
    its value from the point before (NBODY's later data sets, l. 1190-1194)."""
    raw = sw["points"]
    if not isinstance(raw, list) or not raw:
        ctx.fail(sw, "points", "sweep.points", f"expected a list of mappings quantity: value, got {raw!r}")
    names: list[str] = []
    parsed = []
    for i, pt in enumerate(raw):
        p = f"sweep.points[{i + 1}]"
        if not isinstance(pt, dict) or not pt:
            ctx.fail(raw, i, p, f"expected a mapping quantity: value, got {pt!r}")
        row = {}
        for k in pt:
            q = settable(pt, k, f"{p}.{k}")
            row[q] = ctx.number(pt, k, f"{p}.{k}", Q.get(q).unit, required=True)
            if q not in names:
                names.append(q)
        parsed.append(row)
    current = {q: _initial(q, inputs, level1) for q in names}
    values = []
    for row in parsed:
        current.update(row)
        values.append(tuple(current[q] for q in names))
    return tuple(names), tuple(values)


# --- the case schema (workbench.case.schema): each section declared once, next to its reader ------
_SCHEMES = ("manual", "automatic", "multidimensional", "grid")
_STEP = ("automatic", "multidimensional", "grid")
ROOT = Section(ROOT_PATH, "Case", (
    Key("schema", "whole", default=SCHEMA, low=SCHEMA, high=SCHEMA, doc="the version of the case format"),
    Key("name", "text", doc="the case's name (default: the file's stem)"),
    Key("description", "text", doc="what the case is"),
    Key("reference", "text", doc="where its numbers come from (a manual's lines, a paper)"),
    Key("mode", "text", plugin_kind="modes",
        doc="the analysis mode that runs the case (an installed `workbench.modes` plugin); default: the mode "
            "whose applies(case) holds, a plugin's before the built-in sweep, level2, level1, trajectory"),
    Key("epoch", "epoch", quantity="epoch", nbody="DTOFFJ, TOFFT",
        doc="the departure epoch: an ISO date with a time scale (`2033-04-01T00:00:00 TDB`; TDB, TT, UTC), "
            "`{date, scale}` or NBODY's `{julian_day, fraction, scale}`; the input quantity `epoch` is TDB s "
            "past J2000"),
), doc="The keys of the case itself; every other top-level key is a section.")
MODEL = Section("model", "Model", (
    Key("dimensions", "choice", default=2, choices=(2, 3), doc="2: planar (z = 0), 3: spatial"),
    Key("forces", "uses", plugin_kind="forces", default="point-mass",
        doc="the force terms; exactly one central body (point-mass); each float option is the input "
            "`forces.<plugin>.<option>`"),
    Key("integrator", "use", plugin_kind="integrators", default="dp87",
        doc="the trajectory integrator (dp87: RK8(7)13M; nbody-rk4: NBODY's RK4)"),
    Key("formulation", "use", plugin_kind="formulations", default="cowell",
        doc="the equations of motion (cowell, or orbit-elements: Gauss's equations (109)-(114))"),
    Key("adjoints", "choice", default="full", choices=("full", "nbody"),
        doc="full: the adjoints of every force term; nbody: NBODY's reduced set without the Earth and air "
            "terms (l. 462)"),
    Key("ephemeris", "use", plugin_kind="ephemerides",
        doc="the ephemeris of EPHEM starts, moving targets and the n-body force (default jpl-de where the case "
            "needs one)"),
), doc="The physical model: force terms, integrator, formulation, adjoints, ephemeris.",
    quantities=("forces.<plugin>.<option>",))
VEHICLE = Section("vehicle", "Vehicle", (
    Key("stages", "sections", section="vehicle.stages[i]", required=True,
        doc="the trajectory phases, 1 to 10 (NBODY's stages)"),
    Key("aerodynamics", "section", section="vehicle.aerodynamics", doc="Mach tables of drag and lift"),
) + VEHICLE_FACTOR_KEYS + tuple(
    Key(name, "section", section=f"vehicle.{name}", doc=doc) for name, doc in (
        ("electric", "the electric spacecraft's mass budget (eqs. (1)-(13))"),
        ("launch", "the analytic high-thrust launch"), ("spiral", "the analytic escape spiral"),
        ("capture", "the analytic high-thrust capture"))),
    doc="The vehicle and its stages.", manual="l. 1294-1357", quantities=("vehicle.*",))
STAGE = Section("vehicle.stages[i]", "Stage", (
    Key("duration", unit="s", low=0.0, strict_low=True, quantity="stage[i].duration", nbody="TB > 0",
        doc="flight time of the stage (or end_time)"),
    Key("end_time", unit="s", quantity="stage[i].duration", nbody="TB < 0",
        doc="cumulative time at the end of this stage (instead of duration)"),
    Key("mass", unit="kg", low=0.0, strict_low=True, quantity="stage[i].mass", nbody="VMASS > 0",
        doc="mass at the start of the stage (required for stage 1; absent: continuous)"),
    Key("isp", unit="s", low=0.0, strict_low=True, quantity="stage[i].isp", nbody="ISP",
        doc="specific impulse (required for a thrusting stage)"),
    Key("thrust_to_weight", unit="1", low=0.0, quantity="stage[i].thrust_to_weight", nbody="TW",
        doc="initial thrust over weight at the reference gravity (or flow_rate)"),
    Key("flow_rate", unit="kg/s", low=0.0, quantity="stage[i].flow_rate", nbody="A",
        doc="propellant flow rate (or thrust_to_weight)"),
    Key("steering", "choice", choices=("optimal", "specified", "inertial", "none"),
        doc="optimal: primer steering (eq. (48)); specified: alpha, beta; inertial: a fixed direction "
            "(right_ascension, declination); none: ballistic (default: optimal for a thrusting stage)"),
    Key("right_ascension", unit="deg", default=0.0, quantity="stage[i].right_ascension",
        doc="steering: inertial: the thrust direction's right ascension in the case's frame (MAESTRO's RAI)"),
    Key("declination", unit="deg", low=-1.5707963267948966, high=1.5707963267948966, default=0.0,
        quantity="stage[i].declination",
        doc="steering: inertial: the thrust direction's declination in the case's frame (MAESTRO's DECI)"),
    Key("coast", "flag", default=True, nbody="COAST", doc="coast arcs allowed (optimal steering, eq. (49))"),
    Key("alpha", unit="deg", default=0.0, nbody="ALPHA", doc="specified thrust angle in the plane"),
    Key("beta", unit="deg", default=0.0, nbody="BETA", doc="specified thrust angle out of the plane"),
    Key("alpha_reference", "choice", default="velocity", choices=("velocity", "circumferential"),
        nbody="ALPHAC", doc="what alpha is measured from (eq. (44))"),
    Key("step", unit="s", low=0.0, strict_low=True, nbody="STEP", doc="initial step (default t_f/100)"),
) + STAGE_EXTRA_KEYS + STAGE_PROGRAM_KEYS, doc="One trajectory phase.", repeated=True, manual="l. 1294-1329",
    quantities=("stage[i].*",), template="{duration: 100 d, mass: 1000 kg, isp: 3000 s, thrust_to_weight: 1.0e-4}",
    alternatives=((("duration",), ("end_time",)), (("thrust_to_weight",), ("flow_rate",)), (("mass",), ("mass_drop",))))
INITIAL_STATE = Section("initial_state", "Initial state", (
    Key("position", "vector", unit="m", quantity="initial.{x}",
        doc="Cartesian position about the central body (l. 1372-1373)"),
    Key("velocity", "vector", unit="m/s", quantity="initial.v{x}",
        doc="Cartesian velocity"),
    Key("earth_fixed", "section", section="initial_state.earth_fixed", nbody="MODEI = 4",
        doc="a start on the rotating Earth"),
    Key("ephemeris", "section", section="initial_state.ephemeris", nbody="EPHEM = T",
        doc="a departure body's state from the ephemeris (a body name or a mapping)"),
    Key("elements", "section", section="initial_state.elements", nbody="MODEI = -1, 1",
        doc="orbit elements"),
), doc="One form of the initial state: position and velocity, elements, earth_fixed or ephemeris.",
    manual="l. 1366-1408", alternatives=((("position", "velocity"), ("earth_fixed",), ("ephemeris",), ("elements",)),))
ELEMENTS = Section("initial_state.elements", "Orbit elements", (
    Key("eccentricity", unit="1", low=0.0, required=True, quantity="elements.eccentricity", nbody="E"),
    Key("argument_of_pericenter", unit="deg", required=True, quantity="elements.argument_of_pericenter",
        nbody="OMEGA"),
    Key("node", unit="deg", required=True, quantity="elements.node", nbody="NODE"),
    Key("inclination", unit="deg", low=0.0, required=True, quantity="elements.inclination", nbody="INCL",
        doc="0 in a 2-D case"),
    Key("mean_anomaly", unit="deg", required=True, quantity="elements.mean_anomaly", nbody="MA"),
    Key("semilatus_rectum", unit="m", low=0.0, strict_low=True, required=True,
        quantity="elements.semilatus_rectum", nbody="RECTUM"),
), doc="The initial state as orbit elements (sketch (g)).", manual="l. 1375-1383", quantities=("elements.*",),
    template="{eccentricity: 0, argument_of_pericenter: 0 deg, node: 0 deg, inclination: 0 deg, "
             "mean_anomaly: 0 deg, semilatus_rectum: 1 AU}")
EPHEMERIS_START = Section("initial_state.ephemeris", "Ephemeris start", (
    Key("body", "text", required=True, doc="the departure body (a body of model.ephemeris)"),
    Key("distance", unit="m", default=0.0, quantity="departure.distance",
        doc="the start this far ahead of the body along its heliocentric velocity"),
    Key("speed", unit="m/s", default=0.0, quantity="departure.speed", doc="excess speed along its velocity"),
), doc="EPHEM = T: R, V of the departure body at the epoch.", manual="l. 1402-1408",
    quantities=("departure.distance", "departure.speed"), template="{body: earth}")
COSTATES = Section("costates", "Costates", (
    Key("lambda_v", "vector", unit="kg s/m", quantity="costate.lambda_v.{x}", nbody="LAMDA(1-3)",
        doc="the primer vector Lambda (LAMDA)"),
    Key("lambda_r", "vector", unit="kg/m", quantity="costate.lambda_r.{x}", nbody="LAMDA(4-6)",
        doc="Lambda_r (LAMDA)"),
    Key("lambda_m", unit="1", default=0.0, quantity="costate.lambda_m", nbody="LAMDA(7)", doc="lambda_m"),
    Key("psi0", unit="deg", default=0.0, quantity="psi0", nbody="PS", doc="the alternative set, eqs. (74)-(79)"),
    Key("psi_dot0", unit="deg/s", default=0.0, quantity="psi_dot0", nbody="DPS"),
    Key("kappa0", unit="1", default=0.0, quantity="kappa0", nbody="KAPPA"),
    Key("kappa_dot0", unit="1/s", default=0.0, quantity="kappa_dot0", nbody="DKAPPA"),
    Key("lambda0", unit="kg s/m", default=1.0, low=0.0, strict_low=True, quantity="lambda0", nbody="LAM"),
), doc="The initial costates of the first optimal stage: LAMDA (lambda_v, lambda_r, lambda_m) or the "
       "alternative set (2-D); or the value `auto`: level 1 finds them (level1.start).", manual="l. 1425-1441",
    quantities=("costate.*", "psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0"),
    alternatives=((("lambda_v", "lambda_r", "lambda_m"), ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0")),))
EVENT = Section("events[i]", "Event", (
    Key("quantity", "quantity", required=True, doc="a trajectory quantity", nbody="LOOKX"),
    Key("equals", unit="(the quantity's)", required=True, doc="the value where the event fires", nbody="XLOOK"),
    Key("action", "choice", default="continue", choices=("continue", "end-stage", "end-flight"), nbody="ENDX"),
    Key("once", "flag", default=False, doc="stop looking after the first (a minus sign on LOOKX)"),
    Key("armed_when", "section", section="events[i].armed_when", nbody="LOOKSW, SWLOOK",
        doc="armed only once a quantity is above a value"),
), doc="User events on any trajectory quantity.", repeated=True, manual="l. 1472-1487",
    template="{quantity: r, equals: 1 AU, action: continue}")
ARMED = Section("events[i].armed_when", "Event arming", (
    Key("quantity", "quantity", required=True, doc="a trajectory quantity"),
    Key("above", unit="(the quantity's)", required=True, doc="armed when the quantity is above this"),
), template="{quantity: t, above: 0 s}")
LEVEL1 = Section("level1", "Level 1", (
    Key("preset", "choice", default="free", choices=tuple(PRESETS), nbody="NOPT",
        doc="the end conditions and variables implied (Table IV)"),
    Key("nopt", "whole", low=-7, high=7, nbody="NOPT", doc="NBODY's NOPT (instead of preset; < 0: finite differences)"),
    Key("match", "mapping", doc="targets: quantity: value, or quantity: {target, weight} (DESIRE, WEIGHT; "
                                "weights default to eq. (94))", nbody="DESIRE, WEIGHT"),
    Key("vary", "quantities", doc="input quantities varied besides the preset's"),
    Key("tolerance", unit="1", low=0.0, strict_low=True, default=1e-4, nbody="TOLER",
        doc="converged when tau < tolerance"),
    Key("erstar", unit="1", low=0.0, strict_low=True, default=1.0, nbody="ERSTAR", doc="tau*"),
    Key("maxnum", "whole", default=500, low=1, nbody="MAXNUM", doc="trajectories allowed"),
    Key("partials", "choice", default="auto", choices=("auto", "integrated", "finite-difference"),
        doc="integrated (sensitivity equations) or finite differences"),
    Key("perturbation", unit="1", default=-1e-4, nbody="PERTNR", doc="relative step of finite-difference partials"),
    Key("search_step", unit="1", default=-1e-2, nbody="PERTEN", doc="relative initial step of the univariate search"),
    Key("solver", "use", plugin_kind="solvers", default=DEFAULT_SOLVER, doc="the level-1 solver"),
    Key("nbvp", "whole", low=1, nbody="NBVP", doc="the stage where the costates start (default: the first "
                                                   "optimally steered)"),
    Key("optimize", "list", choices=OPTIMIZE_KEYS, nbody="OPTC, OPTA, OPTVB1, OPTVB2",
        doc="optimum vehicle parameters by the transversality conditions (70a)-(70d)"),
    Key("arrival", "section", section="level1.arrival", nbody="EPHEM = T", doc="targets from the ephemeris"),
    Key("start", "section", section="level1.start", doc="how costates: auto finds the costates"),
), doc="The boundary-value problem: vary inputs to match end conditions.", manual="l. 1489-1512",
    template="{preset: free, tolerance: 1.0e-4}")
ARRIVAL = Section("level1.arrival", "Arrival (ephemeris)", (
    Key("body", "text", required=True, doc="the arrival body (a body of model.ephemeris)"),
    Key("targets", "choice", default="both", choices=ARRIVAL_TARGETS,
        doc="the body's position (x, y, z), velocity (vx, vy, vz) or both as targets"),
    Key("distance", unit="m", default=0.0, doc="the target point this far ahead of the body along its velocity"),
    Key("speed", unit="m/s", default=0.0, doc="excess speed along the body's velocity"),
), manual="l. 1402-1408, 1503", template="{body: mars, targets: both}")
START = Section("level1.start", "Costate search", (
    Key("method", "choice", default="both", choices=START_METHODS,
        doc="homotopy (smoothed throttle, continued), multistart (exact problem) or both"),
    Key("samples", "whole", default=8, low=1, doc="random starts"),
    Key("seed", "whole", default=0, low=0, doc="the starts' generator"),
    Key("workers", "whole", low=1, doc="processes (default one per CPU; 1: in this process)"),
    Key("smoothing", "choice", default="log", choices=("log", "quadratic"), doc="the smoothed throttle's penalty"),
    Key("epsilon", unit="1", default=1e-6, low=0.0, strict_low=True, high=0.5,
        doc="where the continuation ends"),
    Key("epsilon_start", unit="1", doc="where it starts (default max(1, 10 epsilon))"),
    Key("criterion", "quantity", default="payload_ratio", doc="ranks the solutions (an output quantity)"),
    Key("maximize", "flag", default=True, doc="the best has the largest criterion (false: the smallest)"),
    Key("solver", "use", plugin_kind="solvers", default=DEFAULT_SOLVER, doc="solves the starts' problems"),
    Key("thrust_start", unit="1", default=0.5, low=0.0, strict_low=True, high=10.0,
        doc="the homotopy's last two tries start at this multiple of stage 1's thrust (1: no such tries)"),
    Key("draw", "choice", default="orbit-rate", choices=START_DRAWS,
        doc="orbit-rate: the primer turning at 1/3 to 3 times the orbit's rate at departure (a failed start "
            "tried at the orbit's rate); sphere: uniform on the sphere"),
), doc="costates: auto: starts on the unit sphere of the costates in canonical units.",
    template="{method: both, samples: 8}")
LEVEL2 = Section("level2", "Level 2", (
    Key("vary", "sections", section="level2.vary[i]", required=True, nbody="IAA",
        doc="quantities to optimize: names or mappings {quantity, perturbation, low, high}"),
    Key("objective", "quantity", default="payload_ratio", nbody="IBB", doc="the criterion Gamma (an output)"),
    Key("tolerance", unit="1", default=1e-3, nbody="TOL2", doc="eq. (134): > 0 maximizes, < 0 minimizes"),
    Key("maxnum", "whole", low=1, nbody="MAXNUM", doc="runs for levels 1 and 2 together (default level1.maxnum)"),
    Key("max_error", unit="1", default=0.3, low=0.0, strict_low=True,
        doc="a change of Z is cut back while the starting level-1 error exceeds it (l. 1153)"),
    Key("max_cutbacks", "whole", default=6, low=0, doc="halvings of a change before it counts as a failure"),
    Key("falter_runs", "whole", low=1, doc="runs per level-1 re-solve (default automatic)"),
    Key("optimizer", "use", plugin_kind="optimizers", default="nbody-univariate", doc="the level-2 optimizer"),
), doc="Optimize a criterion over inputs or level-1 targets, re-solving level 1 at each change.",
    manual="l. 1139-1181, 1514-1522", template="{vary: [\"stage[1].isp\"], objective: payload_ratio}")
LEVEL2_VARY = Section("level2.vary[i]", "Level-2 variable", (
    Key("quantity", "quantity", required=True, nbody="IAA", doc="an input or a level-1 target target.<q>"),
    Key("perturbation", unit="1", default=1e-3, nbody="PERT2", doc="initial step, a fraction of the value"),
    Key("low", unit="(the quantity's)", doc="lower bound"),
    Key("high", unit="(the quantity's)", doc="upper bound"),
), repeated=True, template="{quantity: \"stage[1].isp\"}")
SWEEP = Section("sweep", "Sweep", (
    Key("scheme", "choice", choices=_SCHEMES, required=True,
        doc="manual (a list of points), automatic (steps chosen), multidimensional (eq. (135)), grid"),
    Key("criterion", "quantity", doc="the C(IBB) of the YIELDS lines (default the level-2 objective or "
                                     "payload_ratio)"),
    Key("fit_order", "whole", default=1, low=0, nbody="MORDER", doc="order of the extrapolation"),
    Key("fit_points", "whole", default=2, low=1, nbody="MAXPTS", doc="points of the extrapolation"),
    Key("falter_runs", "whole", low=1, doc="runs per point before the iteration falters"),
    Key("quantity", "quantity", nbody="NSWEEP", schemes=("manual", "automatic"), doc="the swept quantity"),
    Key("values", "list", nbody="SVALUE", schemes=("manual", "automatic"), doc="its values"),
    Key("points", "list", schemes=("manual",), doc="a list of mappings {quantity: value}"),
    Key("to", "mapping", schemes=("multidimensional",), doc="quantity: sought value S2, eq. (135)"),
    Key("print_at", "list", schemes=("multidimensional",), doc="l_s values in (0, 1] with a printout"),
    Key("grid", "mapping", schemes=("grid",), doc="quantity: [values]: every combination"),
    Key("workers", "whole", low=1, schemes=("grid",), doc="processes (default one per CPU; 1: in this process)"),
    Key("executor", "text", default="processes", schemes=("grid",),
        doc="where the points run: processes (the local pool) or a Dask scheduler's address (tcp://host:port)"),
    Key("target_error", unit="1", low=0.0, strict_low=True, default=0.1, nbody="ERRBAR", schemes=_STEP,
        doc="the starting level-1 error a step aims at"),
    Key("max_error", unit="1", low=0.0, strict_low=True, default=0.3, schemes=_STEP,
        doc="a step is cut back above it"),
    Key("first_step", unit="1", low=0.0, strict_low=True, high=1.0, default=0.01, schemes=_STEP,
        doc="relative first step (l. 1198)"),
    Key("max_growth", unit="1", low=1.0, default=3.0, schemes=_STEP, doc="largest ratio of two steps"),
    Key("max_cutbacks", "whole", default=8, low=0, schemes=_STEP, doc="step reductions in a row before giving up"),
), doc="Sweeps of level-1 or level-2 solutions, or a grid of independent points.", manual="l. 1183-1220, 1524-1544",
    template="{scheme: manual, quantity: \"stage[1].isp\", values: [3000 s, 3500 s]}")
OUTPUT = Section("output", "Output", (
    Key("steps", "whole", default=0, low=0, nbody="STEPS", doc="a full-output block every STEPS steps (0: only "
                                                                "at interrupts)"),
    Key("interval", unit="s", low=0.0, default=0.0, nbody="DELMAX", doc="a full-output block every interval "
                                                                        "(instead of steps)"),
    Key("export", "uses", plugin_kind="exporters",
        doc="files written after the run: {use: <exporter>, file: PATH relative to the case's folder, ...options}"),
), manual="l. 1465")
SWEEP_KEYS = {s: SWEEP.names(s)[len(_SWEEP_COMMON):] for s in _SCHEMES}
CORE_SECTIONS = (ROOT, MODEL, VEHICLE, STAGE, AERODYNAMICS) + ELECTRIC_SECTIONS + (
    INITIAL_STATE, EARTH_FIXED, ELEMENTS, EPHEMERIS_START, COSTATES, EVENT, ARMED, LEVEL1, ARRIVAL, START, LEVEL2,
    LEVEL2_VARY, SWEEP, OUTPUT)
CORE_PATHS = frozenset(s.path for s in CORE_SECTIONS)
