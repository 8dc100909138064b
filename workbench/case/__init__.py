"""Case files: the frozen case model and its YAML loader."""

from .loader import load_case, loads_case
from .model import (Case, EventSpec, Level1Spec, Level2Spec, Level2Variable, MatchSpec, PluginUse,
                    StageSpec, SweepSpec)

__all__ = ["Case", "EventSpec", "Level1Spec", "Level2Spec", "Level2Variable", "MatchSpec", "PluginUse",
           "StageSpec", "SweepSpec", "load_case", "loads_case"]
