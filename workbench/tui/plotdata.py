"""The plots of a result as data: :mod:`workbench.plots` (headless, shared with
``workbench plot``), under the name the TUI's modules import."""

from ..plots import (AU, DAY, SHOW, PlotSpec, Series, Track, radius_of, specs, specs_from_json,
                     target_radius, tracks)

__all__ = ["AU", "DAY", "SHOW", "PlotSpec", "Series", "Track", "radius_of", "specs", "specs_from_json",
           "target_radius", "tracks"]
