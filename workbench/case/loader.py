"""Load and validate a case file (YAML) into a frozen :class:`~workbench.case.model.Case`.

Every error names the file, the line, the key path, the bad value and what is allowed,
e.g. ``cases/x.yaml:14: vehicle.stages[1].isp: expected a value > 0 s, got 'fast'``.
Values may carry units (``500 d``, ``29.7847 km/s``); bare numbers are in the unit the
key documents (NBODY's: SI, with angles in degrees).
"""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType

from .. import quantities as Q
from ..errors import CaseError, PluginError, WorkbenchError
from ..options import validate as validate_options
from ..registry import Registry, default_registry
from ..units import UnitError, parse_value
from ..yamlio import load as load_yaml
from .model import Case, EventSpec, Level1Spec, MatchSpec, PluginUse, StageSpec

SCHEMA = 1
PRESETS = {
    "free": 0,
    "cartesian-rendezvous": 1,
    "polar-rendezvous": 2,
    "free-optimal": 6,
    "free-optimum-angle": 7,
}
SUPPORTED_PRESETS = (0, 1, 2, 6, 7)
TOP_KEYS = ("schema", "name", "description", "reference", "model", "vehicle", "initial_state",
            "costates", "events", "level1", "output")


class _Ctx:
    """Locates errors: file name, line marks, and the key path being read."""

    def __init__(self, file, marks):
        self.file, self.marks = file, marks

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
                self.fail(mapping, key, f"{path}.{key}" if path else key,
                          f"unknown key {key!r} (allowed: {', '.join(allowed)})")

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

    def use(self, mapping, key, path, kind, registry, default=None):
        if isinstance(mapping, list):
            block = mapping[key]
        else:
            block = mapping.get(key, default)
        if block is None:
            return None
        if isinstance(block, str):
            block = {"use": block}
        if not isinstance(block, dict) or "use" not in block:
            self.fail(mapping, key, path, f"expected a mapping with 'use: <{kind[:-1]} name>'")
        try:
            cls = registry.get(kind, block["use"])
        except PluginError as exc:
            line = self.marks.line(block, "use") or self.marks.line(mapping, key)
            raise CaseError(str(exc), file=self.file, line=line, key=f"{path}.use") from None

        def where(opt, message):
            self.fail(block, opt, f"{path}.{opt}", message)

        opts = validate_options(getattr(cls, "options", ()), block, where)
        return PluginUse(block["use"], MappingProxyType(opts))


def load_case(path, registry: Registry | None = None) -> Case:
    """Read and validate a case file."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise WorkbenchError(f"{path}: cannot read the case file ({exc.strerror})") from None
    return loads_case(text, str(path), registry)


def loads_case(text: str, file: str | None = None, registry: Registry | None = None) -> Case:
    """Validate case text (``file`` names it in messages)."""
    registry = registry or default_registry()
    data, marks = load_yaml(text, file)
    ctx = _Ctx(file, marks)
    if not isinstance(data, dict):
        raise CaseError("a case file is a YAML mapping with keys " + ", ".join(TOP_KEYS), file=file, line=1)
    ctx.known(data, TOP_KEYS, "")
    schema = data.get("schema", SCHEMA)
    if schema != SCHEMA:
        ctx.fail(data, "schema", "schema", f"unsupported schema {schema!r} (supported: {SCHEMA})")
    name = str(data.get("name") or (Path(file).stem if file else "case"))
    inputs: dict[str, float] = {}

    # --- model -------------------------------------------------------------------
    model = ctx.mapping(data, "model", "model")
    ctx.known(model, ("dimensions", "forces", "integrator"), "model")
    dims = model.get("dimensions", 2)
    if dims not in (2, 3):
        ctx.fail(model, "dimensions", "model.dimensions", f"expected 2 or 3, got {dims!r}")
    forces_raw = model.get("forces", [{"use": "point-mass", "body": "sun"}])
    if not isinstance(forces_raw, list) or not forces_raw:
        ctx.fail(model, "forces", "model.forces", "expected a list of 'use:' blocks")
    forces = tuple(ctx.use(forces_raw, i, f"model.forces[{i + 1}]", "forces", registry)
                   for i in range(len(forces_raw)))
    central = [f for f in forces if "body" in f.options]
    if len(central) != 1:
        ctx.fail(model, "forces", "model.forces",
                 "exactly one central-body force (point-mass) is needed")
    central_body = central[0].options["body"]
    integrator = ctx.use(model, "integrator", "model.integrator", "integrators", registry,
                         default={"use": "nbody-rk4"})

    # --- vehicle -------------------------------------------------------------------
    vehicle = ctx.mapping(data, "vehicle", "vehicle", required=True)
    ctx.known(vehicle, ("stages",), "vehicle")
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
        ctx.known(st, ("duration", "end_time", "mass", "isp", "thrust_to_weight", "flow_rate",
                       "steering", "coast", "alpha", "beta", "alpha_reference", "step"), sp)
        if "duration" in st and "end_time" in st:
            ctx.fail(st, "end_time", f"{sp}.end_time", "give duration or end_time, not both")
        if "end_time" in st:  # NBODY's negative TB: cumulative time of stages 1..i
            end = ctx.number(st, "end_time", f"{sp}.end_time", "s", low=elapsed, strict_low=True)
            duration = end - elapsed
        else:
            duration = ctx.number(st, "duration", f"{sp}.duration", "s", low=0.0, strict_low=True,
                                  required=True)
        elapsed += duration
        inputs[f"stage[{i}].duration"] = duration
        mass = ctx.number(st, "mass", f"{sp}.mass", "kg", low=0.0, strict_low=True,
                          required=(i == 1))
        if mass is not None:
            inputs[f"stage[{i}].mass"] = mass
        given = [k for k in ("thrust_to_weight", "flow_rate") if k in st]
        if len(given) > 1:
            ctx.fail(st, given[1], f"{sp}.{given[1]}",
                     "enter only one of thrust_to_weight, flow_rate (NBODY l. 1304)")
        steering = ctx.choice(st, "steering", f"{sp}.steering", ("optimal", "specified", "none"),
                              "optimal" if given else "none")
        thrust_input = given[0] if given else "none"
        if steering != "none" and thrust_input == "none":
            ctx.fail(st, "steering", f"{sp}.steering",
                     "a thrusting stage needs thrust_to_weight or flow_rate")
        if thrust_input != "none":
            isp = ctx.number(st, "isp", f"{sp}.isp", "s", low=0.0, strict_low=True, required=True)
            inputs[f"stage[{i}].isp"] = isp
            inputs[f"stage[{i}].{thrust_input}"] = ctx.number(
                st, thrust_input, f"{sp}.{thrust_input}", "kg/s" if thrust_input == "flow_rate" else "1",
                low=0.0)
        else:
            inputs[f"stage[{i}].isp"] = ctx.number(st, "isp", f"{sp}.isp", "s", low=0.0,
                                                   strict_low=True, default=1.0)
        stages.append(StageSpec(
            index=i, thrust_input=thrust_input, mass_input="set" if mass is not None else "continuous",
            steering=steering, coast=ctx.flag(st, "coast", f"{sp}.coast", True),
            alpha=ctx.number(st, "alpha", f"{sp}.alpha", "deg", default=0.0),
            beta=ctx.number(st, "beta", f"{sp}.beta", "deg", default=0.0),
            alpha_reference=ctx.choice(st, "alpha_reference", f"{sp}.alpha_reference",
                                       ("velocity", "circumferential"), "velocity"),
            step=ctx.number(st, "step", f"{sp}.step", "s", low=0.0, strict_low=True)))

    # --- initial state ---------------------------------------------------------------
    init = ctx.mapping(data, "initial_state", "initial_state", required=True)
    ctx.known(init, ("position", "velocity"), "initial_state")
    pos = ctx.vector(init, "position", "initial_state.position", "m", dims)
    vel = ctx.vector(init, "velocity", "initial_state.velocity", "m/s", dims)
    if pos is None or vel is None:
        ctx.fail(init, None, "initial_state", "needs position and velocity (Cartesian, l. 1372-1373)")
    if sum(x * x for x in pos) == 0.0:
        ctx.fail(init, "position", "initial_state.position", "the position must not be the body centre")
    for ax, x, vx in zip("xyz", pos, vel):
        inputs[f"initial.{ax}"] = x
        inputs[f"initial.v{ax}"] = vx

    # --- costates ------------------------------------------------------------------
    cost = ctx.mapping(data, "costates", "costates")
    direct_keys = ("lambda_v", "lambda_r", "lambda_m")
    alt_keys = ("psi0", "psi_dot0", "kappa0", "kappa_dot0", "lambda0")
    ctx.known(cost, direct_keys + alt_keys, "costates")
    optimal = any(s.steering == "optimal" for s in stages)
    if any(k in cost for k in alt_keys) and any(k in cost for k in direct_keys):
        ctx.fail(cost, None, "costates", "give either lambda_v/lambda_r/lambda_m (LAMDA) or the "
                 "alternative set psi0, psi_dot0, kappa0, kappa_dot0, lambda0 (eqs. 74-79), not both")
    form = "alternative" if any(k in cost for k in alt_keys) else "direct"
    if optimal and not cost:
        ctx.fail(data, None, "costates", "optimal steering needs initial costates: lambda_v, lambda_r, "
                 "lambda_m, or psi0, psi_dot0, kappa0, kappa_dot0, lambda0")
    if form == "direct":
        for key, qname, unit in (("lambda_v", "costate.lambda_v", "kg s/m"),
                                 ("lambda_r", "costate.lambda_r", "kg/m")):
            vec = ctx.vector(cost, key, f"costates.{key}", unit, dims) or [0.0, 0.0, 0.0]
            for ax, x in zip("xyz", vec):
                inputs[f"{qname}.{ax}"] = x
        inputs["costate.lambda_m"] = ctx.number(cost, "lambda_m", "costates.lambda_m", "1", default=0.0)
        if optimal and all(inputs[f"costate.lambda_v.{a}"] == 0.0 for a in "xyz"):
            ctx.fail(cost, "lambda_v", "costates.lambda_v", "the primer vector must not be zero")
    else:
        if dims != 2:
            ctx.fail(cost, None, "costates", "the alternative set psi0... is for 2-dimensional cases (l. 1431)")
        for key, unit in (("psi0", "deg"), ("psi_dot0", "deg/s"), ("kappa0", "1"), ("kappa_dot0", "1/s"),
                          ("lambda0", "kg s/m")):
            inputs[key] = ctx.number(cost, key, f"costates.{key}", unit,
                                     default=1.0 if key == "lambda0" else 0.0)
        if inputs["lambda0"] <= 0.0:
            ctx.fail(cost, "lambda0", "costates.lambda0", f"expected a value > 0, got {cost['lambda0']!r}")

    # --- events ---------------------------------------------------------------------
    events = []
    ev_raw = data.get("events", [])
    if not isinstance(ev_raw, list):
        ctx.fail(data, "events", "events", "expected a list of events")
    for i, ev in enumerate(ev_raw, start=1):
        ep = f"events[{i}]"
        if not isinstance(ev, dict):
            ctx.fail(ev_raw, i - 1, ep, "expected a mapping")
        ctx.known(ev, ("quantity", "equals", "action", "once", "armed_when"), ep)
        qn = _state_quantity(ctx, ev, "quantity", f"{ep}.quantity")
        q = Q.get(qn)
        target = ctx.number(ev, "equals", f"{ep}.equals", q.unit, required=True)
        action = ctx.choice(ev, "action", f"{ep}.action", ("continue", "end-stage", "end-flight"), "continue")
        armed_q, armed_v = None, 0.0
        if "armed_when" in ev:
            arm = ctx.mapping(ev, "armed_when", f"{ep}.armed_when")
            ctx.known(arm, ("quantity", "above"), f"{ep}.armed_when")
            armed_q = _state_quantity(ctx, arm, "quantity", f"{ep}.armed_when.quantity")
            armed_v = ctx.number(arm, "above", f"{ep}.armed_when.above", Q.get(armed_q).unit, required=True)
        events.append(EventSpec(qn, target, action, ctx.flag(ev, "once", f"{ep}.once", False),
                                armed_q, armed_v, marks.line(ev_raw, i - 1)))

    # --- level 1 --------------------------------------------------------------------
    level1 = None
    if "level1" in data:
        level1 = _level1(ctx, data, dims, stages, form, registry)

    # --- output ---------------------------------------------------------------------
    out = ctx.mapping(data, "output", "output")
    ctx.known(out, ("steps", "interval"), "output")
    if "steps" in out and "interval" in out:
        ctx.fail(out, "interval", "output.interval", "enter only one of steps, interval (NBODY l. 1465)")
    steps = out.get("steps", 0)
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
        ctx.fail(out, "steps", "output.steps", f"expected a whole number >= 0, got {steps!r}")
    interval = ctx.number(out, "interval", "output.interval", "s", low=0.0, default=0.0)

    return Case(name=name, description=str(data.get("description", "")).strip(), file=file,
                dimensions=dims, central_body=central_body, forces=forces, integrator=integrator,
                stages=tuple(stages), inputs=MappingProxyType(inputs), costate_form=form,
                events=tuple(events), level1=level1, output_steps=steps, output_interval=interval,
                reference=str(data.get("reference", "")), raw=MappingProxyType(data))


def _state_quantity(ctx, mapping, key, path):
    name = mapping.get(key)
    try:
        q = Q.get(str(name))
    except KeyError:
        q = None
    if q is None or q.kind != "state":
        ctx.fail(mapping, key, path, f"unknown trajectory quantity {name!r} (valid: {Q.suggest(None, 'state')})")
    return q.name


def _level1(ctx, data, dims, stages, form, registry) -> Level1Spec:
    l1 = ctx.mapping(data, "level1", "level1")
    ctx.known(l1, ("preset", "nopt", "vary", "match", "tolerance", "erstar", "maxnum", "partials",
                   "perturbation", "search_step", "solver"), "level1")
    if "preset" in l1 and "nopt" in l1:
        ctx.fail(l1, "nopt", "level1.nopt", "give preset or nopt, not both")
    if "nopt" in l1:
        nopt = l1["nopt"]
        if isinstance(nopt, bool) or not isinstance(nopt, int) or abs(nopt) > 7:
            ctx.fail(l1, "nopt", "level1.nopt", f"expected an integer -7..7 (Table IV), got {nopt!r}")
    else:
        preset = l1.get("preset", "free")
        if preset not in PRESETS:
            ctx.fail(l1, "preset", "level1.preset", f"expected one of {', '.join(PRESETS)}, got {preset!r}")
        nopt = PRESETS[preset]
    forced_fd = nopt < 0
    nopt = abs(nopt)
    if nopt not in SUPPORTED_PRESETS:
        ctx.fail(l1, "nopt" if "nopt" in l1 else "preset", "level1.nopt",
                 f"NOPT {nopt} is not available yet (available: {', '.join(map(str, SUPPORTED_PRESETS))})")
    if nopt in (2, 3, 4, 5) and dims != 2:
        ctx.fail(l1, "preset", "level1.preset", f"NOPT {nopt} is for 2-dimensional cases (Table IV)")
    first = stages[0]
    match_raw = l1.get("match", {})
    if not isinstance(match_raw, dict):
        ctx.fail(l1, "match", "level1.match", "expected a mapping quantity: target")
    vary_auto: list[str] = []
    match_auto: list[str] = []
    axes = "xy" if dims == 2 else "xyz"
    if nopt == 1:
        vary_auto = [f"costate.lambda_v.{a}" for a in axes] + [f"costate.lambda_r.{a}" for a in axes]
        match_auto = [f"v{a}" for a in axes] + list(axes)
    elif nopt == 2:
        vary_auto = ["costate.lambda_v.x", "costate.lambda_v.y", "costate.lambda_r.x", "costate.lambda_r.y"]
        match_auto = ["r", "v", "gamma", "theta"]
    if vary_auto and not first.coast:
        # all-propulsion (COAST=F): the initial flow rate or T/W replaces lambda_1 (Table IV note b)
        vary_auto[0] = f"stage[1].{first.thrust_input}"
    if vary_auto and form == "alternative" and nopt in (1, 2):
        pass  # the alternative set starts the first trajectory; the preset iterates lambdas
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
                     f"unknown input quantity {name!r} (valid: {Q.suggest(None, 'input')}, stage[i].*)")
        if q.name in vary:
            ctx.fail(extra, i, f"level1.vary[{i + 1}]", f"{q.name!r} is varied twice")
        vary.append(q.name)
    for name in match_auto:
        if name not in match_raw:
            ctx.fail(l1, "match", "level1.match",
                     f"preset NOPT {nopt} needs a target for {name!r} (targets: {', '.join(match_auto)})")
    matches = []
    order = match_auto + [k for k in match_raw if Q.canonical(str(k)) not in match_auto]
    for key in order:
        try:
            q = Q.get(str(key))
        except KeyError:
            q = None
        if q is None or q.kind == "input":
            ctx.fail(match_raw, key, f"level1.match.{key}",
                     f"unknown output quantity {key!r} (valid: {Q.suggest(None, 'state')}, "
                     f"{Q.suggest(None, 'vehicle')})")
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
    if len(vary) != len(matches):
        ctx.fail(l1, None, "level1", f"{len(vary)} varied quantities ({', '.join(vary)}) but "
                 f"{len(matches)} targets ({', '.join(m.quantity for m in matches)}): they must be equal")
    if len(vary) > 10:
        ctx.fail(l1, "vary", "level1.vary", f"at most 10 variables (NBODY l. 649), got {len(vary)}")
    partials = ctx.choice(l1, "partials", "level1.partials", ("auto", "integrated", "finite-difference"),
                          "finite-difference" if forced_fd else "auto")
    solver = ctx.use(l1, "solver", "level1.solver", "solvers", registry, default={"use": "nbody-hybrid"})
    maxnum = l1.get("maxnum", 500)
    if isinstance(maxnum, bool) or not isinstance(maxnum, int) or maxnum < 1:
        ctx.fail(l1, "maxnum", "level1.maxnum", f"expected a whole number >= 1, got {maxnum!r}")
    return Level1Spec(
        preset=nopt, vary=tuple(vary), match=tuple(matches),
        tolerance=ctx.number(l1, "tolerance", "level1.tolerance", "1", low=0.0, strict_low=True, default=1e-4),
        erstar=ctx.number(l1, "erstar", "level1.erstar", "1", low=0.0, strict_low=True, default=1.0),
        maxnum=maxnum, partials=partials,
        perturbation=ctx.number(l1, "perturbation", "level1.perturbation", "1", default=-1e-4),
        search_step=ctx.number(l1, "search_step", "level1.search_step", "1", default=-1e-2),
        solver=solver)
