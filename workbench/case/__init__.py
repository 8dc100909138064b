"""Case files: the frozen case model and its YAML loader."""

from .loader import load_case, loads_case
from .model import Case, EventSpec, Level1Spec, MatchSpec, PluginUse, StageSpec

__all__ = ["Case", "EventSpec", "Level1Spec", "MatchSpec", "PluginUse", "StageSpec",
           "load_case", "loads_case"]
