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


# A case or a deck is a few kilobytes; a larger file is not one (and would cost time and memory)
MAX_INPUT_BYTES = 1 << 20


def read_text(path, what: str) -> str:
    """The text of an input file (``what``: "case file", "deck"): UTF-8 (a byte-order mark
    is allowed), at most :data:`MAX_INPUT_BYTES`; a file that is neither says where it goes
    wrong, one that cannot be read says why."""
    from pathlib import Path

    path = Path(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise WorkbenchError(f"{path}: cannot read the {what} ({exc.strerror})") from None
    if len(raw) > MAX_INPUT_BYTES:
        raise CaseError(f"larger than {MAX_INPUT_BYTES >> 10} KiB: not a {what}", file=str(path))
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line_start = raw.rfind(b"\n", 0, exc.start) + 1
        raise CaseError(f"not UTF-8 text: byte 0x{raw[exc.start]:02x} at column {exc.start - line_start + 1} "
                        f"cannot be decoded (save the file as UTF-8)", file=str(path),
                        line=raw.count(b"\n", 0, exc.start) + 1) from None
