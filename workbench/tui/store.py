"""Case files on disk and the history of runs: what the case browser lists.

Headless (no Textual): discovery loads each file with the same loader as ``workbench
validate``, so a broken case shows the CLI's message; the history is a JSON-lines file
of headline figures per run, kept outside the working tree (``$XDG_STATE_HOME``) so that
browsing cases never dirties a checkout.

What the browser shows of each file (name, kind, the loader's message) is kept in an index
in the cache folder, by the file's path and the digest of its text and the registry's
:meth:`~workbench.registry.Registry.fingerprint` (the installed plugins and the source of
the packages that provide them), so that opening the TUI again reads no case and imports
no plugin: only a file changed since, or every file after a change to the code, is read
again. Opening a case always reads and checks it anew.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from ..case import load_case
from ..errors import WorkbenchError
from ..outfiles import finite_json, write_atomic
from ..registry import cache_root, default_registry

MODE_LABELS = {"trajectory": "trajectory", "level1": "level 1", "level2": "level 2",
               "sweep": "sweep", "mission": "mission mode"}


def mode_label(mode: str | None) -> str:
    return MODE_LABELS.get(mode, mode or "invalid")


@dataclass(frozen=True)
class CaseSummary:
    """What the browser shows of a valid case."""
    name: str
    mode: str | None
    stages: int
    vary: int | None  # level-1 variables, None without a level 1
    description: str
    reference: str

    @classmethod
    def of(cls, case) -> "CaseSummary":
        return cls(case.name, case.mode, len(case.stages), len(case.level1.vary) if case.level1 else None,
                   case.description, case.reference)


@dataclass
class CaseEntry:
    path: Path
    summary: CaseSummary | None
    error: str | None
    rel: str = ""  # the path below the folder it was found in: short and unique

    @property
    def name(self) -> str:
        return self.summary.name if self.summary else self.path.stem

    @property
    def kind(self) -> str:
        return mode_label(self.summary.mode) if self.summary else "invalid"


def load_entry(path: Path, registry=None) -> CaseEntry:
    try:
        return CaseEntry(path, CaseSummary.of(load_case(path, registry)), None)
    except WorkbenchError as exc:
        return CaseEntry(path, None, str(exc))
    except OSError as exc:
        return CaseEntry(path, None, f"{path}: cannot read the case file ({exc.strerror})")
    except Exception as exc:  # a loader bug must not hide the other cases
        return CaseEntry(path, None, f"{path}: {type(exc).__name__}: {exc}")


class CaseIndex:
    """The browser's entries by path and the digest of the file's text, valid for one registry
    fingerprint (see the module text); ``path=None`` keeps nothing (a registry with
    plugins given in code)."""

    LIMIT = 5000  # entries kept: those of this scan first, then the newest others

    def __init__(self, path: Path | None, fingerprint: str | None):
        self.path, self.fingerprint = (path, fingerprint) if fingerprint else (None, None)
        self.files: dict[str, dict] = {}
        self.changed = False
        if self.path is None:
            return
        try:
            data = json.loads(self.path.read_text())
            if data.get("fingerprint") == fingerprint:
                self.files = data["files"]
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            pass  # no index yet, or a torn one: every file is read

    @staticmethod
    def _stamp(path: Path) -> str:
        # the text's digest, not its modification time: two saves within one tick of the
        # file system's clock (a few ms) would share a time
        return hashlib.sha1(path.read_bytes()).hexdigest()

    def get(self, path: Path) -> CaseEntry | None:
        try:
            rec = self.files.get(str(path.resolve()))
            if rec is None or rec["stamp"] != self._stamp(path):
                return None
            summary = CaseSummary(**rec["summary"]) if rec["summary"] is not None else None
            return CaseEntry(path, summary, rec["error"])
        except (OSError, TypeError, KeyError):
            return None

    def put(self, entry: CaseEntry) -> None:
        if self.path is None:
            return
        try:
            stamp = self._stamp(entry.path)
        except OSError:
            return  # gone while it was read: nothing to keep
        summary = None if entry.summary is None else entry.summary.__dict__
        self.files[str(entry.path.resolve())] = {"stamp": stamp, "summary": summary, "error": entry.error}
        self.changed = True

    def save(self, scanned) -> None:
        if self.path is None or not self.changed:
            return
        keys = {str(Path(p).resolve()) for p in scanned}
        keep = {k: v for k, v in self.files.items() if k in keys}
        for k, v in reversed(list(self.files.items())):
            if len(keep) >= self.LIMIT:
                break
            keep.setdefault(k, v)
        try:  # an index that cannot be written costs only the next start-up's reading
            self.path.parent.mkdir(parents=True, exist_ok=True)
            write_atomic(self.path, json.dumps({"fingerprint": self.fingerprint, "files": keep}))
        except OSError:
            pass


def default_index(registry=None) -> CaseIndex:
    registry = registry or default_registry()
    return CaseIndex(cache_root() / "case-index.json", registry.fingerprint())


def discover(folders, registry=None, index: CaseIndex | None = None) -> list[CaseEntry]:
    """Every ``*.yaml``/``*.yml`` under the folders (or the files themselves), sorted; what
    the index holds of an unchanged file is taken from there (``index`` defaults to the
    cache folder's for this registry)."""
    seen: dict[Path, str] = {}
    for folder in map(Path, folders):
        if folder.is_file():
            seen.setdefault(folder, folder.name)
        elif folder.is_dir():
            for p in sorted([*folder.rglob("*.yaml"), *folder.rglob("*.yml")]):
                seen.setdefault(p, str(p.relative_to(folder)))
    index = index if index is not None else default_index(registry)
    entries = []
    for p, rel in seen.items():
        e = index.get(p)
        if e is None:
            e = load_entry(p, registry)
            index.put(e)
        e.rel = rel
        entries.append(e)
    index.save(seen)
    return entries


def _json_line(entry: dict) -> str:
    """One history line, strict JSON (a NaN payload ratio of a failed run is null)."""
    return json.dumps(finite_json(entry)[0], allow_nan=False) + "\n"


def default_history_path() -> Path:
    base = os.environ.get("XDG_STATE_HOME") or Path.home() / ".local" / "state"
    return Path(base) / "workbench" / "history.jsonl"


def headline_entry(path, result) -> dict:
    """One history line: when, status and the headline figures of a result."""
    h = result.headline()
    return {"file": str(Path(path).resolve()) if path else None, "case": result.case_name,
            "when": time.strftime("%Y-%m-%d %H:%M:%S"), "status": result.status,
            "runs": result.runs, "trajectories": result.trajectories,
            "payload_ratio": h.get("payload_ratio"), "delta_v": h.get("delta_v"),
            "wall_s": round(result.wall_s, 3), "message": result.message}


class History:
    """Runs by case file; ``path=None`` keeps them in memory only (tests)."""

    def __init__(self, path: Path | None):
        self.path = Path(path) if path else None
        self.entries: list[dict] = []
        if self.path and self.path.exists():
            for line in self.path.read_text().splitlines():
                try:
                    self.entries.append(json.loads(line))
                except json.JSONDecodeError:
                    continue  # a torn line from a crash: skip it, keep the rest

    def add(self, entry: dict) -> None:
        self.entries.append(entry)
        if self.path:
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
                with open(self.path, "a") as fh:
                    fh.write(_json_line(entry))
            except OSError:
                pass  # history is a convenience; a read-only home must not stop a run

    def rename(self, old, new) -> None:
        """Keep a renamed case's runs (the file is rewritten: renames are rare)."""
        old_key, new_key = str(Path(old).resolve()), str(Path(new).resolve())
        for e in self.entries:
            if e.get("file") == old_key:
                e["file"] = new_key
        if self.path and self.path.exists():
            try:
                write_atomic(self.path, "".join(_json_line(e) for e in self.entries))
            except OSError:
                pass

    def for_case(self, path) -> list[dict]:
        key = str(Path(path).resolve())
        return [e for e in self.entries if e.get("file") == key]

    def last(self, path) -> dict | None:
        runs = self.for_case(path)
        return runs[-1] if runs else None


def short_result(entry: dict | None) -> str:
    """The browser's "last result" cell."""
    if not entry:
        return ""
    text = entry["status"]
    if entry.get("payload_ratio") is not None:
        text += f" {entry['payload_ratio']:.5f}"
    if entry.get("runs"):
        text += f", {entry['runs']} runs"
    return text
