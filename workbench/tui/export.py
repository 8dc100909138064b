"""Export of the plots (:mod:`workbench.tui.plotdata`) to PNG or SVG with matplotlib.

matplotlib is optional (``pip install 'trajectory-workbench[plots]'``): it is imported
only here, only when an export is asked for, with the Agg backend so no display is
needed. Headless: no Textual here.
"""

from __future__ import annotations

import io
import re
from pathlib import Path

from ..errors import WorkbenchError
from ..outfiles import write_atomic

FORMATS = ("png", "svg")
MISSING = ("plot export needs matplotlib, which is not installed: "
           "pip install 'trajectory-workbench[plots]' (or pip install matplotlib)")
_STYLES = {"line": "-", "dashed": "--", "dotted": ":", "step": "-", "thin": "-"}


def slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower() or "case"


def export(specs, folder, stem: str, fmt: str = "png") -> list[Path]:
    """Write one file per plot, ``<folder>/<stem>-<plot>.<fmt>``; returns the paths."""
    if fmt not in FORMATS:
        raise WorkbenchError(f"unknown plot format {fmt!r} (formats: {', '.join(FORMATS)})")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise WorkbenchError(MISSING) from None
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for spec in specs:
        fig, ax = plt.subplots(figsize=(7, 5.5 if spec.equal else 4.5))
        right = None
        for s in spec.series:
            target = ax
            if s.right:
                right = right or ax.twinx()
                target = right
            kw = dict(label=s.label, linestyle=_STYLES.get(s.style, "-"), linewidth=1.2)
            if s.style == "thin":  # a sweep's other points: light, behind the final trajectory
                kw.update(linewidth=0.6, alpha=0.5)
            if s.style == "step":
                target.step(s.x, s.y, where="post", alpha=0.6, **kw)
            elif s.style == "marker":
                target.plot(s.x, s.y, "k.", label=s.label, markersize=5, zorder=3)  # above a contour map
            elif s.style == "marker-line":
                target.plot(s.x, s.y, "o-", label=s.label, markersize=4, linewidth=1.2)
            else:
                target.plot(s.x, s.y, **kw)
        contour = getattr(spec, "contour", None)
        if contour is not None:  # a 2-D grid: the criterion over the scattered (or gridded) points
            x, y, z, label = contour
            ok = [i for i in range(len(z)) if z[i] == z[i]]
            if len(ok) >= 3 and len(set(x[ok])) > 1 and len(set(y[ok])) > 1:
                filled = ax.tricontourf(x[ok], y[ok], z[ok], levels=12, cmap="viridis")
                fig.colorbar(filled, ax=ax, label=label)
        ax.set(title=spec.title, xlabel=spec.xlabel, ylabel=spec.ylabel)
        ax.grid(True, alpha=0.3)
        if spec.equal:
            ax.set_aspect("equal", adjustable="datalim")
        if right is not None:
            right.set_ylabel(spec.ylabel_right)
            right.set_ylim(-0.1, 1.6)
        handles = [h for a in (ax, right) if a is not None for h in a.get_legend_handles_labels()[0]]
        if handles and contour is None:  # beside the axes, so it never covers a curve
            ax.legend(handles=handles, fontsize="small", loc="upper left", bbox_to_anchor=(1.02 if right is None
                                                                                       else 1.12, 1.0))
        path = folder / f"{stem}-{spec.name}.{fmt}"
        image = io.BytesIO()
        fig.savefig(image, format=fmt, dpi=120, bbox_inches="tight")
        plt.close(fig)
        write_atomic(path, image.getvalue())  # an export cut short never leaves half a file
        paths.append(path)
    return paths
