"""Case files on disk and the history of runs: what the case browser lists.

Headless (no Textual): discovery loads each file with the same loader as ``workbench
validate``, so a broken case shows the CLI's message; the history is a JSON-lines file
of headline figures per run, kept outside the working tree (``$XDG_STATE_HOME``) so that
browsing cases never dirties a checkout.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

from ..case import load_case
from ..case.model import Case
from ..errors import WorkbenchError
from ..outfiles import finite_json, write_atomic

MODE_LABELS = {"trajectory": "trajectory", "level1": "level 1", "level2": "level 2",
               "sweep": "sweep", "mission": "mission mode"}


def mode_label(mode: str | None) -> str:
    return MODE_LABELS.get(mode, mode or "invalid")


@dataclass
class CaseEntry:
    path: Path
    case: Case | None
    error: str | None
    rel: str = ""  # the path below the folder it was found in: short and unique

    @property
    def name(self) -> str:
        return self.case.name if self.case else self.path.stem

    @property
    def kind(self) -> str:
        return mode_label(self.case.mode) if self.case else "invalid"


def load_entry(path: Path, registry=None) -> CaseEntry:
    try:
        return CaseEntry(path, load_case(path, registry), None)
    except WorkbenchError as exc:
        return CaseEntry(path, None, str(exc))
    except OSError as exc:
        return CaseEntry(path, None, f"{path}: cannot read the case file ({exc.strerror})")
    except Exception as exc:  # a loader bug must not hide the other cases
        return CaseEntry(path, None, f"{path}: {type(exc).__name__}: {exc}")


def discover(folders, registry=None) -> list[CaseEntry]:
    """Every ``*.yaml``/``*.yml`` under the folders (or the files themselves), sorted."""
    seen: dict[Path, str] = {}
    for folder in map(Path, folders):
        if folder.is_file():
            seen.setdefault(folder, folder.name)
        elif folder.is_dir():
            for p in sorted([*folder.rglob("*.yaml"), *folder.rglob("*.yml")]):
                seen.setdefault(p, str(p.relative_to(folder)))
    entries = [load_entry(p, registry) for p in seen]
    for e in entries:
        e.rel = seen[e.path]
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
