"""Read an NBODY deck: stacked NAMELIST data sets, each assignment with its line.

NBODY reads every case with one NAMELIST read (l. 1228-1230, 1265); cases are stacked one
after another (fig. 2). A deck here is a text file of NAMELIST groups, ``&NAME ... /`` or
the IBM form ``$NAME ... $END`` (any group name: the manual never names it), with ``!``
comments. A file with no group at all is read as one data set, so the input lists as the
manual prints them (``TB=4.32E7 ...``) read too. The comment lines before the first group
are the deck's title.

Values are read by f90nml, the maintained Fortran namelist parser (repeat counts ``5*0``,
``1.49597893D11``, ``T``/``.TRUE.``, skipped elements ``343, , 2``), one assignment at a
time so that each keeps its line and a bad one leaves the rest of the deck readable. A
subscript ``WEIGHT(3)=365`` starts at that element and, as in Fortran, further values fill
the elements after it (``PFLOW(2)=140, 150`` sets PFLOW(2) and PFLOW(3)).
"""

from __future__ import annotations

import contextlib
import io
import re
import warnings
from dataclasses import dataclass

import f90nml


@dataclass(frozen=True)
class Assignment:
    """``NAME(start)= values`` of one data set."""

    name: str  # upper case
    start: int  # 1-based first element
    values: tuple  # f90nml values; None for a skipped element
    line: int
    subscript: bool = False  # NAME(k)= rather than NAME=


@dataclass(frozen=True)
class DataSet:
    group: str
    line: int
    assignments: tuple[Assignment, ...]


@dataclass(frozen=True)
class Problem:
    """Something of the deck that could not be read or converted."""

    line: int | None
    variable: str
    message: str

    def text(self, file: str) -> str:
        where = f"{file}:{self.line}: " if self.line else f"{file}: "
        return f"{where}{self.variable + ': ' if self.variable else ''}{self.message}"


@dataclass(frozen=True)
class Deck:
    file: str
    title: tuple[str, ...]  # the comment lines before the first data set
    data_sets: tuple[DataSet, ...]
    problems: tuple[Problem, ...]  # what could not be read


_GROUP_START = re.compile(r"[&$]([A-Za-z]\w*)")
_GROUP_END = re.compile(r"/|[&$](?:END\b)?", re.IGNORECASE)
_ASSIGN = re.compile(r"(?<![\w.])([A-Za-z]\w*)\s*(\(\s*([^)]*?)\s*\))?\s*=")


def _mask(text: str) -> tuple[str, str, list[str]]:
    """(``text`` with comments and quoted strings blanked, ``text`` with only the comments
    blanked, the comment of every line); blanks keep every position and newline, so the
    structure is found in the first and the values read from the second."""
    masked, plain = [], []
    comments = [""] * (text.count("\n") + 1)
    quote = None
    line = 0
    i = 0
    while i < len(text):
        c = text[i]
        if c == "\n":
            quote = None  # a string does not run past the end of its line
            line += 1
            masked.append(c)
        elif quote:
            masked.append(" ")
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
            masked.append(" ")
        elif c == "!":
            end = text.find("\n", i)
            end = len(text) if end < 0 else end
            comments[line] = text[i + 1:end].strip()
            masked.append(" " * (end - i))
            plain.append(" " * (end - i))
            i = end
            continue
        else:
            masked.append(c)
        plain.append(c)
        i += 1
    return "".join(masked), "".join(plain), comments


def _line_at(text: str, pos: int) -> int:
    return text.count("\n", 0, pos) + 1


def read(text: str, file: str = "deck") -> Deck:
    """Split a deck into data sets of assignments; what cannot be read is a :class:`Problem`."""
    masked, plain, comments = _mask(text)
    problems: list[Problem] = []
    spans = []  # (group name, start of body, end of body, line of the group)
    pos = 0
    while True:
        m = _GROUP_START.search(masked, pos)
        if m is None or m.group(1).upper() == "END":
            if m is not None:
                problems.append(Problem(_line_at(masked, m.start()), "", "group end without a group start"))
                pos = m.end()
                continue
            break
        end = _GROUP_END.search(masked, m.end())
        if end is None:
            problems.append(Problem(_line_at(masked, m.start()), "", f"the group &{m.group(1)} has no end "
                                    "('/' or '&END')"))
            spans.append((m.group(1), m.end(), len(masked), _line_at(masked, m.start())))
            break
        spans.append((m.group(1), m.end(), end.start(), _line_at(masked, m.start())))
        pos = end.end()
    if not spans and "=" in masked:  # the input list as the manual prints it: one data set, no groups
        spans = [("", 0, len(masked), 1)]
    if not spans:
        return Deck(file, tuple(c for c in comments if c), (), tuple(problems))
    first_line = spans[0][3]
    title = tuple(c for c in comments[:first_line - 1] if c) if spans[0][0] else ()
    for prev_end, (_, start, _, _) in zip([0] + [s[2] for s in spans], spans):
        stray = masked[prev_end:start]
        stray = _GROUP_START.sub("", stray) if stray else stray
        stray = re.sub(r"^\s*/|[&$]END", "", stray, flags=re.IGNORECASE)
        if stray.strip():
            line = _line_at(masked, prev_end + len(stray) - len(stray.lstrip()))
            problems.append(Problem(line, "", f"text outside a NAMELIST group: {stray.strip()[:40]!r}"))
    data_sets = [DataSet(name, line, tuple(_assignments(plain, masked, start, stop, problems)))
                 for name, start, stop, line in spans]
    return Deck(file, title, tuple(data_sets), tuple(problems))


def _assignments(plain, masked, start, stop, problems):
    body = masked[start:stop]
    found = list(_ASSIGN.finditer(body))
    lead = body[:found[0].start()] if found else body
    if lead.strip(" \t\n,"):
        problems.append(Problem(_line_at(masked, start + len(lead) - len(lead.lstrip())), "",
                                f"expected NAME=value, got {lead.strip()[:40]!r}"))
    for m, nxt in zip(found, found[1:] + [None]):
        name = m.group(1).upper()
        line = _line_at(masked, start + m.start())
        value_text = plain[start + m.end(): start + (nxt.start() if nxt else len(body))]
        sub = m.group(3)
        first = 1
        if sub is not None:
            if not re.fullmatch(r"\d+", sub):
                problems.append(Problem(line, f"{name}({sub})", "expected one whole-number subscript, as in "
                                        "WEIGHT(3)=365"))
                continue
            first = int(sub)
            if first < 1:
                problems.append(Problem(line, f"{name}({sub})", "subscripts start at 1"))
                continue
        try:
            values = _values(name, value_text)
        except ValueError as exc:
            problems.append(Problem(line, name, f"cannot read the value {value_text.strip()[:40]!r} ({exc})"))
            continue
        yield Assignment(name, first, values, line, sub is not None)


def _values(name: str, value_text: str) -> tuple:
    """The values of one assignment, read by f90nml (``NAME(1:)=`` so that every value is kept)."""
    source = f"&deck {name}(1:)= {value_text.strip().rstrip(',')} /\n"
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
            warnings.simplefilter("ignore")
            group = f90nml.reads(source)["deck"]
    except Exception as exc:  # f90nml's own errors are of several types (and assertions)
        raise ValueError(str(exc) or "not a Fortran constant") from None
    value = group.get(name.lower())
    if value is None and not value_text.strip():
        raise ValueError("no value")
    if not isinstance(value, list):
        value = [value]
    return tuple(value)
