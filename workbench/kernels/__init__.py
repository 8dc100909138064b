"""Compiled numeric kernels (numba, ``cache=True``), SI units, importing nothing else of
the project.

numba's disk cache checks only the source file of each cached function, not the modules
it calls: after an edit of one kernel file, a cached kernel of another file that calls it
would still run the old code. So a package's cache is stamped with a digest of all its
kernel sources and cleared when they change (a cheap check at import). This package
stamps itself; a plugin package whose kernels call each other across files calls
:func:`stamp_cache` on its own folder (the built-in plugins do). Generated dynamics
modules need none of this: their file names are digests of every source they import.
"""

import hashlib
from pathlib import Path

_HERE = Path(__file__).resolve().parent


def stamp_cache(root, depends=()) -> None:
    """Clear the numba cache files under ``root`` when any ``.py`` file under ``root`` or
    in the folders ``depends`` changed since the last stamp."""
    root = Path(root).resolve()
    digest = hashlib.sha256()
    sources = sorted(root.rglob("*.py")) + sorted(p for d in depends for p in Path(d).glob("*.py"))
    for src in sources:
        digest.update(str(src.relative_to(src.parents[1])).encode())
        digest.update(src.read_bytes())
    stamp = digest.hexdigest()
    mark = root / "__pycache__" / "kernels.sources.sha256"
    try:
        if mark.exists() and mark.read_text() == stamp:
            return
        mark.parent.mkdir(exist_ok=True)
        for cache in [root / "__pycache__", *root.rglob("__pycache__")]:
            for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
                f.unlink(missing_ok=True)
        mark.write_text(stamp)
    except OSError:
        pass  # a read-only installation: numba then caches elsewhere or not at all


stamp_cache(_HERE)
