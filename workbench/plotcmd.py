"""``workbench plot RESULT.json [-o DIR] [--format png|svg] [--all]`` and ``workbench run
--plots DIR``: the TUI's figures as files (matplotlib), from a results JSON or a result
just computed: the trajectory with its targets, kappa with the engine state, the mass,
and for sweeps, grids and level 2 the criterion against the swept quantities (a contour
map for a two-dimensional grid). The curves are :mod:`workbench.plots`'s, as in the TUI.
"""

from __future__ import annotations

import json
from pathlib import Path

from .errors import WorkbenchError


def _stem(path) -> str:
    from .tui.export import slug

    return slug(Path(path).stem)


def write_result_plots(case, result, folder, fmt: str = "png", show: str = "final") -> list[Path]:
    """The figures of a result in memory (``workbench run --plots DIR``)."""
    from . import plots
    from .tui.export import export

    return export(_drawn(plots.specs(case, result, show)), folder, _stem(case.file or case.name), fmt)


def _drawn(specs):
    """The figures with something to draw (a grid's points carry no trajectories)."""
    return [s for s in specs if s.series or s.contour is not None]


def write_json_plots(path, folder=None, fmt: str = "png", show: str = "final") -> list[Path]:
    """The figures of a results JSON (``workbench plot``); ``folder`` defaults to the JSON's."""
    from . import plots
    from .tui.export import export

    try:
        data = json.loads(Path(path).read_text())
    except OSError as exc:
        raise WorkbenchError(f"{path}: cannot read the results file ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise WorkbenchError(f"{path}:{exc.lineno}: not a results JSON ({exc.msg})") from None
    if not isinstance(data, dict) or not isinstance(data.get("plots"), dict):
        raise WorkbenchError(f"{path}: plots: no plot data in this file (a results JSON of `workbench run "
                             f"--json` has it from this version on; a run that flew no trajectory has none)")
    return export(_drawn(plots.specs_from_json(data["plots"], show)), folder or Path(path).parent, _stem(path), fmt)


def add_parser(sub) -> None:
    p = sub.add_parser("plot", help="write the figures of a results JSON (PNG or SVG, matplotlib)")
    p.add_argument("result", help="a results file of `workbench run --json`")
    p.add_argument("-o", "--output", metavar="DIR", help="folder for the figures (default: the JSON's folder)")
    p.add_argument("--format", choices=("png", "svg"), default="png")
    p.add_argument("--all", action="store_true", help="sweeps: every solved point, not only the final trajectory")
    p.set_defaults(fn=cmd_plot)


def cmd_plot(args) -> int:
    paths = write_json_plots(args.result, args.output, args.format, "all" if args.all else "final")
    from .cli import err

    for p in paths:
        err.print(f"wrote {p}", markup=False)
    return 0
