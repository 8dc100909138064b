"""Errors for bad input: every message names the file, the line, the key and what is allowed."""

from __future__ import annotations


class WorkbenchError(Exception):
    """A user error with a clear message (the CLI prints it without a traceback)."""


class CaseError(WorkbenchError):
    """A problem in a case file, located by file, line and key path.

    Reads ``cases/x.yaml:14: vehicle.stages[1].isp: expected a number > 0, got 'fast'``.
    """

    # a message quoting a huge value (a 10 000-item list given for a number) keeps its
    # start, where the reason is, and its end, where the value ends
    MAX_MESSAGE = 600

    def __init__(self, message: str, *, file: str | None = None, line: int | None = None,
                 key: str | None = None):
        if len(message) > self.MAX_MESSAGE:
            message = f"{message[:400]} ... ({len(message) - 550} characters left out) ... {message[-150:]}"
        self.file, self.line, self.key, self.detail = file, line, key, message
        where = ""
        if file:
            where = f"{file}:{line}: " if line else f"{file}: "
        elif line:
            where = f"line {line}: "
        super().__init__(f"{where}{key + ': ' if key else ''}{message}")


class PluginError(WorkbenchError):
    """An unknown or broken plugin."""
