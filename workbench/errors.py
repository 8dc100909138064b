"""Errors for bad input: every message names the file, the line, the key and what is allowed."""

from __future__ import annotations


class WorkbenchError(Exception):
    """A user error with a clear message (the CLI prints it without a traceback)."""


class CaseError(WorkbenchError):
    """A problem in a case file, located by file, line and key path.

    Reads ``cases/x.yaml:14: vehicle.stages[1].isp: expected a number > 0, got 'fast'``.
    """

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 key: str | None = None):
        self.file, self.line, self.key, self.detail = file, line, key, message
        where = ""
        if file:
            where = f"{file}:{line}: " if line else f"{file}: "
        elif line:
            where = f"line {line}: "
        super().__init__(f"{where}{key + ': ' if key else ''}{message}")


class PluginError(WorkbenchError):
    """An unknown or broken plugin."""


def read_text(path, what: str) -> str:
    """The text of an input file, or a :class:`WorkbenchError` naming it (``what``: "case
    file", "deck")."""
    from pathlib import Path

    try:
        return Path(path).read_text()
    except OSError as exc:
        raise WorkbenchError(f"{path}: cannot read the {what} ({exc.strerror})") from None
