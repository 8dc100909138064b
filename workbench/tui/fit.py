"""Table cells that fit their columns: nothing is clipped without a mark.

Headless (no Textual), so the rules are tested on their own. A column is as wide as its
widest cell and header. Where the columns together are wider than the table, the widest
column that can still give up a character gives one, until they fit:

* a number shortens by switching to E-notation with fewer significant digits (down to
  :data:`MIN_DIGITS`): ``1.03680000E+08`` becomes ``1.0368E+08``, then ``1.037E+08``, never
  ``1.03``;
* text (a case name, a status) is cut, down to :data:`MIN_TEXT` characters, and the cut
  is marked with an ellipsis;
* a header wraps: at its line breaks, spaces and after dots (``costate.`` over
  ``lambda_v.x`` over ``[kg s/m]``), never narrower than its longest word.

Where even the least widths are too wide, nothing is shortened: the columns keep their
whole cells and the table scrolls sideways (shortening would lose digits and still not
fit). So every cell shows whole, or rounded in E-notation, or cut with a mark.
"""

from __future__ import annotations

import math
import re

ELLIPSIS = "…"
MIN_DIGITS = 3  # significant digits a shortened number keeps
MIN_TEXT = 6  # characters a cut text keeps (its ellipsis included)


def clip(text: str, width: int) -> str:
    """``text`` cut to ``width`` characters, the cut marked with an ellipsis."""
    return text if len(text) <= width else text[:max(0, width - 1)] + ELLIPSIS


def _significant(text: str) -> int:
    """Significant digits written in a number's text (``-0.00123`` has 3, ``1.2E+08`` 2)."""
    mantissa = text.lstrip("+-").upper().split("E")[0]
    digits = mantissa.replace(".", "").lstrip("0")
    return max(1, len(digits))


def number_forms(text: str) -> list[str] | None:
    """A number's text and its shorter E-notation forms, each shorter than the one before
    (fewer significant digits, down to MIN_DIGITS); None for text that is not a number."""
    try:
        x = float(text)
    except ValueError:
        return None
    forms = [text]
    if not math.isfinite(x) or x == 0:
        return forms
    for digits in range(_significant(text), MIN_DIGITS - 1, -1):
        form = f"{x:.{digits - 1}E}"
        if len(form) < len(forms[-1]):
            forms.append(form)
    return forms


def shorten(text: str, width: int) -> str:
    """``text`` in at most ``width`` characters: whole, a number in the longest of its
    E-notation forms that fits, else cut with an ellipsis."""
    if len(text) <= width:
        return text
    for form in number_forms(text) or ():
        if len(form) <= width:
            return form
    return clip(text, width)


def _words(line: str) -> list[str]:
    """A header line in the pieces it may wrap between (after spaces and dots)."""
    return [w for w in re.split(r"(?<=[ .])", line) if w]


def wrap_header(header: str, width: int) -> str:
    """A header wrapped to ``width`` at its line breaks, spaces and dots; a word longer
    than ``width`` is cut, marked (only where the column is narrower than its header's
    longest word, which column_widths never makes it)."""
    out = []
    for line in header.split("\n"):
        current = ""
        for word in _words(line):
            if current and len((current + word).rstrip()) > width:
                out.append(current.rstrip())
                current = ""
            current += word
        out.append(current.rstrip())
    return "\n".join(clip(line, width) for line in out)


def _least(text: str) -> int:
    forms = number_forms(text)
    return len(forms[-1]) if forms else min(len(text), MIN_TEXT)


def _least_header(header: str) -> int:
    return max([0, *(len(w.rstrip()) for line in header.split("\n") for w in _words(line))])


def column_widths(headers, rows, total: int, padding: int = 2) -> list[int]:
    """Content widths of the columns (each column takes ``padding`` characters more) that fit
    ``total`` characters where they can, by the rules of the module text."""
    headers = list(headers)
    need = [max([max(map(len, h.split("\n"))), *(len(r[i]) for r in rows if i < len(r))])
            for i, h in enumerate(headers)]
    least = [max([_least_header(h), *(_least(r[i]) for r in rows if i < len(r))]) for i, h in enumerate(headers)]
    widths = list(need)
    if sum(least) + padding * len(least) > total:
        return widths  # it cannot fit: whole cells, and the table scrolls sideways
    excess = sum(widths) + padding * len(widths) - total
    while excess > 0:
        i = max((k for k in range(len(widths)) if widths[k] > least[k]), key=lambda k: widths[k])
        widths[i] -= 1
        excess -= 1
    return widths
