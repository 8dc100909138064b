"""The case model: frozen data parsed from a case file, all values in SI.

Building live objects (plugins, compiled parameter vectors) is a separate step
(:mod:`workbench.engine.flight`), so a sweep point is a modified copy of a case
(:func:`dataclasses.replace` or :meth:`Case.with_inputs`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType


class _Picklable:
    """Frozen data holding read-only mappings (``MappingProxyType``, which pickle refuses)
    travels to worker processes (sweep grids) as plain dicts and comes back read-only."""

    _PROXIES: tuple[str, ...] = ()

    _NESTED: tuple[str, ...] = ()  # of those, the ones holding read-only mappings in turn

    def __getstate__(self):
        return {k: (_plain(v) if k in self._NESTED else dict(v)) if k in self._PROXIES and v is not None else v
                for k, v in self.__dict__.items()}

    def __setstate__(self, state):
        for k, v in state.items():
            if k in self._PROXIES and v is not None:
                v = _proxy(v) if k in self._NESTED else MappingProxyType(v)
            object.__setattr__(self, k, v)


def _plain(v):
    """A read-only mapping (nested ones too) as plain dicts, for pickle."""
    return {k: _plain(x) if isinstance(x, MappingProxyType) else x for k, x in v.items()}


def _proxy(v):
    return MappingProxyType({k: _proxy(x) if isinstance(x, dict) else x for k, x in v.items()})


@dataclass(frozen=True)
class PluginUse(_Picklable):
    """A ``use:`` block: plugin name and validated options."""

    _PROXIES = ("options",)
    name: str
    options: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))


def force_labels(forces) -> list[str]:
    """The addressable prefix of each force term's options: ``forces.<plugin>``, or
    ``forces.<plugin>[k]`` for the k-th of several instances of one plugin."""
    counts: dict[str, int] = {}
    for use in forces:
        counts[use.name] = counts.get(use.name, 0) + 1
    seen: dict[str, int] = {}
    out = []
    for use in forces:
        seen[use.name] = seen.get(use.name, 0) + 1
        out.append(f"forces.{use.name}" if counts[use.name] == 1 else f"forces.{use.name}[{seen[use.name]}]")
    return out


@dataclass(frozen=True)
class StageSpec:
    """One trajectory phase (NBODY stage, l. 1294-1329). Numeric inputs live in
    :attr:`Case.inputs` under ``stage[i].*``; this holds the structure."""

    index: int
    thrust_input: str  # "thrust_to_weight", "flow_rate" or "none"
    mass_input: str  # "set" (stage[i].mass), "continuous" or "drop" (stage[i].mass_drop)
    steering: str  # "optimal", "specified" or "none" (ballistic)
    coast: bool = True  # coast arcs allowed (COAST), optimal steering only
    alpha: float = 0.0  # rad, specified steering
    beta: float = 0.0  # rad
    alpha_reference: str = "velocity"  # or "circumferential" (ALPHAC)
    step: float | None = None  # initial step, s (STEP(i)); default t_f/100
    # specified steering: ALFCOE, eq. (41), NBODY word order t_1, a10, a11, a12, t_2, ...,
    # t_(n+1) (s, rad, rad/s, rad/s^2); empty: the constant alpha
    alpha_table: tuple[float, ...] = ()
    # optimal steering restricted to a set of fixed angles (ALF, eqs. (50)-(52)), rad
    fixed_angles: tuple[float, ...] = ()
    # optimal steering with coast arcs, the throttle smoothed ("log" or "quadratic"): the
    # homotopy's problems (workbench.runners.homotopy); "" is the bang-bang engine
    smoothing: str = ""


@dataclass(frozen=True)
class ElectricSpec:
    """The structure of NBODY's electric-spacecraft model (l. 1294-1357); its numbers are
    inputs ``electric.*``, ``launch.*``, ``spiral.*``, ``capture.*`` of :attr:`Case.inputs`
    (see :mod:`workbench.engine.electric_vehicle`)."""

    solar: bool = False  # SOLAR: power ratio of eq. (8); else constant (nuclear) power
    jettison: bool = False  # DISPO: j = 1, propulsion system and tankage dropped before the retro
    power_input: bool = False  # POWER given: stage 1's flow rate from eq. (7), its mass from (16)
    launch: bool = False  # analytic high-thrust launch, eqs. (15)-(18), (58)-(59)
    spiral: bool = False  # SPIR: analytic low-thrust escape spiral, eqs. (19), (20), (55)
    capture: bool = False  # analytic high-thrust capture, eqs. (11)-(14), (62)-(63)


@dataclass(frozen=True)
class ExportSpec:
    """``output.export``: an exporter plugin and the file it writes (relative to the case's folder)."""

    use: PluginUse
    file: str
    line: int | None = None


@dataclass(frozen=True)
class EventSpec:
    """A user event (LOOKX/XLOOK/ENDX/LOOKSW/SWLOOK, l. 1472-1487)."""

    quantity: str
    target: float  # SI
    action: str  # "continue", "end-stage" or "end-flight"
    once: bool = False  # a minus sign on LOOKX: stop searching after the first
    armed_quantity: str | None = None
    armed_above: float = 0.0
    line: int | None = None


@dataclass(frozen=True)
class MatchSpec:
    quantity: str
    target: float  # SI
    weight: float | None = None  # SI; None: default of eq. (94)
    line: int | None = None


# the level-1 solver of a case that names none: the globalized Newton method (NBODY's hybrid
# iterator, ``nbody-hybrid``, is named by the cases that reproduce the manual's runs)
DEFAULT_SOLVER = "trust-region"


@dataclass(frozen=True)
class StartSpec:
    """How ``costates: auto`` finds the costates (``level1.start``, beyond NBODY).

    ``method``: ``homotopy`` (the smoothing homotopy from normalized starts, taken in turn
    until one converges), ``multistart`` (``samples`` normalized random starts solved on
    the exact problem, ranked by ``criterion``) or ``both`` (every start through the
    homotopy, ranked). The starts are drawn on the unit sphere of the costates in the
    case's canonical units with the generator seeded by ``seed``, as ``draw`` says
    (:meth:`workbench.runners.starts.CostateStarts.draw`); ``workers`` processes
    solve them (None: one per CPU, 1: in this process). ``smoothing`` is the penalty of the
    smoothed throttle and ``epsilon`` the value the continuation from ``epsilon_start`` ends at,
    before the exact switches. The converged starts are ranked by ``criterion`` (largest
    first, or smallest with ``maximize: false``)."""

    method: str = "both"
    samples: int = 8
    seed: int = 0
    workers: int | None = None
    smoothing: str = "log"
    epsilon: float = 1e-6
    epsilon_start: float = 1.0
    criterion: str = "payload_ratio"
    maximize: bool = True  # the best start has the largest criterion (False: the smallest)
    solver: PluginUse = field(default_factory=lambda: PluginUse(DEFAULT_SOLVER))  # of the starts' problems
    line: int | None = None
    # the homotopy's last two formulations start with this multiple of stage 1's thrust (1: not tried)
    thrust_start: float = 0.5
    # where the starts are drawn: orbit-rate (|Lambda_r| = w |Lambda|, w from 1/3 to 3 orbit rates) or sphere
    draw: str = "orbit-rate"


@dataclass(frozen=True)
class ArrivalSpec:
    """EPHEM = T's arrival (l. 1402-1408, 1503): the targets of ``quantities`` (x, y, z and/or
    vx, vy, vz) are the arrival body's state about the central body at epoch + flight time,
    from the case's ephemeris; they move with the epoch and the flight time."""

    body: str
    quantities: tuple[str, ...]
    line: int | None = None
    distance: float = 0.0  # m, the target point this far ahead of the body along its velocity (a
    # sphere-of-influence point where a capture begins: the body's own attraction stays finite)
    speed: float = 0.0  # m/s, excess speed along the body's velocity


@dataclass(frozen=True)
class Level1Spec:
    preset: int  # NBODY NOPT: 0 free, 1 Cartesian rendezvous, 2 polar rendezvous, 6/7 free
    vary: tuple[str, ...]
    match: tuple[MatchSpec, ...]
    tolerance: float = 1e-4  # TOLER
    erstar: float = 1.0  # ERSTAR, tau*
    maxnum: int = 500  # MAXNUM
    partials: str = "auto"  # auto | integrated | finite-difference
    perturbation: float = -1e-4  # PERTNR: relative step of finite-difference partials
    search_step: float = -1e-2  # PERTEN: relative initial step of the univariate search
    solver: PluginUse = field(default_factory=lambda: PluginUse(DEFAULT_SOLVER))
    nbvp: int | None = None  # NBVP: the stage where the boundary-value problem (the costates)
    # starts; None: the first optimally steered stage (l. 1500)
    # OPTC, OPTA, OPTVB1, OPTVB2 as given (flow_rate, isp, launch_speed, retro_speed); their
    # (unknown, condition = 0) pairs are already in vary and match
    optimize: tuple[str, ...] = ()
    arrival: ArrivalSpec | None = None  # EPHEM arrival targets from the ephemeris
    # costates: auto: how the costates are found (None: the case gives them)
    start: StartSpec | None = None


@dataclass(frozen=True)
class Level2Variable:
    """One level-2 variable z_i (IAA(i), l. 1518) with its initial perturbation PERT2(i)
    (a fraction of z_i, l. 1522) and optional bounds (SI; used by bounded optimizers and
    to clip the univariate search)."""

    quantity: str  # an input quantity or a level-1 target ``target.<q>``
    perturbation: float = 1e-3  # PERT2
    low: float | None = None
    high: float | None = None
    line: int | None = None


@dataclass(frozen=True)
class Level2Spec:
    """Level 2 (l. 1139-1181, 1514-1522): extremize the criterion Gamma (IBB) over Z (IAA),
    re-solving level 1 at every change of Z."""

    vary: tuple[Level2Variable, ...]
    objective: str = "payload_ratio"  # IBB: any output quantity
    tolerance: float = 1e-3  # TOL2, eq. (134): > 0 maximise, < 0 minimise
    maxnum: int | None = None  # MAXNUM for levels 1 and 2 together; None: level1.maxnum
    max_error: float = 0.3  # a change of Z is cut back while the initial level-1 error exceeds it (l. 1153)
    max_cutbacks: int = 6  # halvings of a change of Z before it counts as a failure
    falter_runs: int | None = None  # runs (one-line records) per level-1 re-solve; None: automatic
    optimizer: PluginUse = field(default_factory=lambda: PluginUse("nbody-univariate"))

    @property
    def maximize(self) -> bool:
        return self.tolerance > 0.0


@dataclass(frozen=True)
class SweepSpec:
    """A sweep (l. 1183-1220, 1524-1544), or a grid of independent points (beyond NBODY).

    ``scheme``:
    * ``manual``: each point of ``values`` solved in turn (NSWEEP), the third on started from
      a linear extrapolation of X and Z of the two previous solutions (l. 1196);
    * ``automatic``: the program steps ``quantities[0]`` toward each of ``values`` (SVALUE)
      aiming at a starting level-1 error ``target_error`` (l. 1202);
    * ``multidimensional``: all ``quantities`` moved together, S = S1 + l_s (S2 - S1),
      eq. (135), S2 = ``values[0]``, with printouts at the l_s values ``print_at``;
    * ``grid``: every combination of the axis values ``values[i]`` of ``quantities[i]``.
    """

    scheme: str
    quantities: tuple[str, ...]
    values: tuple[tuple[float, ...], ...]  # SI; manual: per point; automatic: (s,) per SVALUE;
    # multidimensional: (S2,); grid: the values of each axis
    parameter: str = ""  # manual: the quantity the extrapolation runs on (NSWEEP)
    print_at: tuple[float, ...] = (1.0,)  # multidimensional: l_s values with a full printout
    criterion: str = "payload_ratio"  # the C(IBB) of the YIELDS lines
    target_error: float = 0.1  # ERRBAR
    max_error: float = 0.3
    first_step: float = 0.01  # relative first step (s2 = 1.01 s1, l. 1198; l_s = 0.01)
    max_growth: float = 3.0  # largest ratio of two successive steps
    max_cutbacks: int = 8  # step reductions in a row before the sweep gives up
    fit_order: int = 1  # MORDER
    fit_points: int = 2  # MAXPTS
    falter_runs: int | None = None  # runs per point before the iteration "falters"
    workers: int | None = None  # grid: processes (None: one per CPU; 1: in this process)
    executor: str = "processes"  # grid: the local pool, or a Dask scheduler address (tcp://...)
    line: int | None = None


@dataclass(frozen=True)
class VehicleSpec:
    """The ``vehicle`` section's structure besides the stages (its numbers are inputs):
    NBODY's electric-spacecraft model (``vehicle.electric``, ``launch``, ``spiral``,
    ``capture``) and the Mach tables CD0C, CDIC, CLC of eqs. (24)-(26) (``vehicle.aerodynamics``,
    NBODY word order M1, a, b, c, M2, ...)."""

    electric: ElectricSpec | None = None
    mach_tables: tuple[tuple[float, ...], ...] = ((), (), ())


@dataclass(frozen=True)
class InitialSpec:
    """The ``initial_state`` section's form (its numbers are inputs): ``cartesian``,
    ``earth-fixed`` (MODEI = 4: inputs earth_fixed.*), ``elements`` (MODEI = -1, 1) or
    ``ephemeris`` (EPHEM = T: R, V of ``departure_body`` at the epoch)."""

    form: str = "cartesian"
    departure_body: str = ""


@dataclass(frozen=True)
class CostatesSpec:
    """The ``costates`` section's form: ``direct`` (LAMDA) or ``alternative`` (PS, DPS,
    KAPPA, DKAPPA, LAM of eqs. (74)-(79)); the values are inputs."""

    form: str = "direct"


@dataclass(frozen=True)
class OutputSpec:
    """The ``output`` section: NBODY's full-output printouts every ``steps`` steps (STEPS)
    or every ``interval`` s (DELMAX), and the files exporters write after the run."""

    steps: int = 0
    interval: float = 0.0
    exports: tuple[ExportSpec, ...] = ()


@dataclass(frozen=True)
class Case(_Picklable):
    _PROXIES = ("inputs", "raw", "sections")
    _NESTED = ("sections",)
    name: str
    description: str
    file: str | None
    dimensions: int
    central_body: str
    forces: tuple[PluginUse, ...]
    integrator: PluginUse
    stages: tuple[StageSpec, ...]
    inputs: MappingProxyType  # quantity name -> SI value
    events: tuple[EventSpec, ...] = ()
    level1: Level1Spec | None = None
    level2: Level2Spec | None = None
    sweep: SweepSpec | None = None
    reference: str = ""
    raw: MappingProxyType | None = None  # the parsed YAML, for round trips
    formulation: PluginUse = field(default_factory=lambda: PluginUse("cowell"))
    adjoints: str = "full"  # or "nbody": NBODY's reduced adjoint equations (l. 462)
    # the solar system: the ephemeris (model.ephemeris) of EPHEM starts and targets and of the
    # n-body force; the departure epoch is the input ``epoch`` (TDB s past J2000)
    ephemeris: PluginUse | None = None
    # the structure of the sections (their numbers are inputs), each owned by its section
    vehicle: VehicleSpec = VehicleSpec()
    initial: InitialSpec = InitialSpec()
    costates: CostatesSpec = CostatesSpec()
    output: OutputSpec = OutputSpec()
    # the values of the sections plugins declare (workbench.case.schema), by path, SI
    sections: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))
    mode_name: str = ""  # the analysis mode (``mode:``, or a plugin mode that applies); "": by structure

    # --- the sections' fields by their former names (read-only) ------------------------------
    @property
    def electric(self) -> ElectricSpec | None:
        """``vehicle.electric``'s model (:attr:`vehicle`), None without one."""
        return self.vehicle.electric

    @property
    def mach_tables(self) -> tuple[tuple[float, ...], ...]:
        return self.vehicle.mach_tables

    @property
    def initial_form(self) -> str:
        return self.initial.form

    @property
    def departure_body(self) -> str:
        return self.initial.departure_body

    @property
    def costate_form(self) -> str:
        return self.costates.form

    @property
    def output_steps(self) -> int:
        return self.output.steps

    @property
    def output_interval(self) -> float:
        return self.output.interval

    @property
    def exports(self) -> tuple[ExportSpec, ...]:
        return self.output.exports

    @property
    def mode(self) -> str:
        """The analysis mode that runs the case: a ``workbench.modes`` plugin's name. The
        case's ``mode:``, or a plugin mode whose ``applies(case)`` holds (both chosen by the
        loader), else the built-in mode of its :attr:`structure`."""
        return self.mode_name or self.structure

    @property
    def structure(self) -> str:
        """``sweep``, ``level2``, ``level1`` or ``trajectory``: the outermost level the case has."""
        if self.sweep is not None:
            return "sweep"
        if self.level2 is not None:
            return "level2"
        return "level1" if self.level1 is not None and self.level1.vary else "trajectory"

    def with_values(self, values, registry=None) -> "Case":
        """A copy with quantities changed by name, values with units as in a case file
        (``{"stage[1].isp": "3100 s"}``), validated by the loader
        (:func:`workbench.case.values.with_values`)."""
        from .values import with_values

        return with_values(self, values, registry)

    def with_inputs(self, **changes) -> "Case":
        """A copy with some inputs replaced (SI values by quantity name)."""
        merged = dict(self.inputs)
        merged.update(changes)
        return replace(self, inputs=MappingProxyType(merged))
