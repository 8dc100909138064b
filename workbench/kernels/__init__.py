"""Compiled numeric kernels (numba, ``cache=True``), SI units, importing nothing else of
the project.

numba's disk cache checks only the source file of each cached function, not the modules
it calls: after an edit of ``dynamics.py`` the cached ``rk4_nbody.integrate`` would still
run the old right-hand side. So the cache is stamped with a digest of all kernel sources
and cleared when they change (a cheap check at import; a recompile takes about 20 s).
"""

import hashlib
from pathlib import Path

_HERE = Path(__file__).resolve().parent


def _stamp_cache() -> None:
    digest = hashlib.sha256()
    for src in sorted(_HERE.glob("*.py")):
        digest.update(src.name.encode())
        digest.update(src.read_bytes())
    stamp = digest.hexdigest()
    cache = _HERE / "__pycache__"
    mark = cache / "kernels.sources.sha256"
    try:
        if mark.exists() and mark.read_text() == stamp:
            return
        cache.mkdir(exist_ok=True)
        for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
            f.unlink(missing_ok=True)
        mark.write_text(stamp)
    except OSError:
        pass  # a read-only installation: numba then caches elsewhere or not at all


_stamp_cache()
