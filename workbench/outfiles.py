"""Output files written so that nothing computed is lost at the end of a run.

* :func:`check_writable` tells before a run whether a file can be written at a path (not a
  folder, its folder creatable and writable), so a long computation never ends on a
  traceback about the output path.
* :func:`write_atomic` writes a temporary file in the target's own folder and renames it
  over the target: a kill, a second Ctrl-C or a full disk during the write leaves the
  previous file whole (or no file), never a truncated one. The rename is atomic only
  within one file system, hence the same folder.
* :func:`write_with_fallback` tries the target, then a fallback file in the system's
  temporary folder, and says where the text went.
* :func:`finite_json` makes data strict JSON: no NaN or Infinity, which Python's json
  module writes bare and every other JSON reader refuses.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

from .errors import WorkbenchError


def check_writable(path) -> None:
    """Raise :class:`WorkbenchError` (with the reason) if a file cannot be written at ``path``.

    Creates the missing folders (the run would create them anyway) and a probe file in
    the folder, which it removes: permissions alone do not tell (read-only mounts, root)."""
    path = Path(path)
    if path.is_dir():
        raise WorkbenchError(f"{path}: is a folder; give a file name")
    above = next((p for p in path.parents if p.exists()), None)
    if above is not None and not above.is_dir():
        raise WorkbenchError(f"{path}: cannot write a file there ({above} is a file, not a folder)")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".probe")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise WorkbenchError(f"{path}: cannot write a file there ({exc.strerror or exc})") from None


def write_atomic(path, text: str | bytes) -> None:
    """Write ``text`` (UTF-8) or bytes to ``path`` through a temporary file in the same
    folder and a rename.

    Any exception (an OSError, a KeyboardInterrupt) removes the temporary file and leaves
    whatever was at ``path`` before untouched."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(text.encode("utf-8") if isinstance(text, str) else text)
            fh.flush()
            os.fsync(fh.fileno())  # the data on disk before the name points at it
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; a results file is an ordinary file
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _read_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# read once, at import (single-threaded): os.umask can only be read by setting it
_UMASK = _read_umask()


def fallback_path(path, tag: str = "") -> Path:
    """Where the text meant for ``path`` goes when ``path`` cannot be written: the system's
    temporary folder, named after the file and this process (``workbench-r-1234.json``)."""
    path = Path(path)
    stem = f"workbench-{path.stem}{'-' + tag if tag else ''}-{os.getpid()}"
    return Path(tempfile.gettempdir()) / f"{stem}{path.suffix or '.txt'}"


def write_with_fallback(path, text: str) -> tuple[Path | None, str]:
    """Write ``text`` atomically to ``path``; if that fails, to :func:`fallback_path`.

    Returns (where it went, the reason ``path`` failed, or ""); where is None when both
    failed (the caller then has the text only)."""
    try:
        write_atomic(path, text)
        return Path(path), ""
    except OSError as exc:
        reason = exc.strerror or str(exc)
    other = fallback_path(path)
    try:
        write_atomic(other, text)
        return other, reason
    except OSError:
        return None, reason


def finite_json(obj, path: str = ""):
    """(a copy of ``obj`` with every non-finite float replaced by None, the paths of those
    floats): strict JSON has no NaN or Infinity, and Python's json writes them bare."""
    nulls: list[str] = []

    def walk(v, where):
        if isinstance(v, dict):
            return {k: walk(x, f"{where}.{k}" if where else str(k)) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [walk(x, f"{where}[{i}]") for i, x in enumerate(v)]
        if isinstance(v, float) and not math.isfinite(v):
            nulls.append(where)
            return None
        return v

    return walk(obj, path), nulls
