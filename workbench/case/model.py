"""The case model: frozen data parsed from a case file, all values in SI.

Building live objects (plugins, compiled parameter vectors) is a separate step
(:mod:`workbench.engine.flight`), so a sweep point is a modified copy of a case
(:func:`dataclasses.replace` or :meth:`Case.with_inputs`).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import MappingProxyType


@dataclass(frozen=True)
class PluginUse:
    """A ``use:`` block: plugin name and validated options."""

    name: str
    options: MappingProxyType = field(default_factory=lambda: MappingProxyType({}))


@dataclass(frozen=True)
class StageSpec:
    """One trajectory phase (NBODY stage, l. 1294-1329). Numeric inputs live in
    :attr:`Case.inputs` under ``stage[i].*``; this holds the structure."""

    index: int
    thrust_input: str  # "thrust_to_weight", "flow_rate" or "none"
    mass_input: str  # "set" (stage[i].mass given) or "continuous"
    steering: str  # "optimal", "specified" or "none" (ballistic)
    coast: bool = True  # coast arcs allowed (COAST), optimal steering only
    alpha: float = 0.0  # rad, specified steering
    beta: float = 0.0  # rad
    alpha_reference: str = "velocity"  # or "circumferential" (ALPHAC)
    step: float | None = None  # initial step, s (STEP(i)); default t_f/100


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
    solver: PluginUse = field(default_factory=lambda: PluginUse("nbody-hybrid"))


@dataclass(frozen=True)
class Case:
    name: str
    description: str
    file: str | None
    dimensions: int
    central_body: str
    forces: tuple[PluginUse, ...]
    integrator: PluginUse
    stages: tuple[StageSpec, ...]
    inputs: MappingProxyType  # quantity name -> SI value
    costate_form: str  # "direct" (LAMDA) or "alternative" (PS, DPS, KAPPA, DKAPPA, LAM)
    events: tuple[EventSpec, ...] = ()
    level1: Level1Spec | None = None
    output_steps: int = 0  # STEPS
    output_interval: float = 0.0  # DELMAX, s
    reference: str = ""
    raw: MappingProxyType | None = None  # the parsed YAML, for round trips

    @property
    def mode(self) -> str:
        return "level1" if self.level1 is not None and self.level1.vary else "trajectory"

    def with_inputs(self, **changes) -> "Case":
        """A copy with some inputs replaced (SI values by quantity name)."""
        merged = dict(self.inputs)
        merged.update(changes)
        return replace(self, inputs=MappingProxyType(merged))
