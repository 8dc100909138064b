"""A DataTable whose columns fit its width (the rules: :mod:`workbench.tui.fit`)."""

from __future__ import annotations

from rich.text import Text
from textual.widgets import DataTable

from ..fit import column_widths, shorten, wrap_header


class FitTable(DataTable):
    """Rows of plain text (never markup) in columns sized from the cells: where the table is
    too narrow, numbers switch to E-notation with fewer digits, text is cut with an
    ellipsis and headers wrap (the header row grows), and a change of width fits them again.
    A cell longer than any before it in its column fits the columns again; any other is
    shortened to its column (so a long live table is fitted only a few times)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._headers: list[str] = []
        self._text_rows: list[tuple[str | None, list[str]]] = []
        self._widths: list[int] = []
        self._longest: list[int] = []  # the longest cell or header line of each column at the last fit
        self._fitted_for: int | None = None
        self._least_header_height = self.header_height  # as asked for; wrapped headers may need more

    @property
    def headers(self) -> list[str]:
        return list(self._headers)

    def text_rows(self) -> list[list[str]]:
        """The cells as given (before shortening)."""
        return [list(cells) for _, cells in self._text_rows]

    def available(self) -> int:
        """Characters the columns may take: the table's width less a vertical scroll bar."""
        width = self.size.width or (self.app.size.width if self.is_attached else 80)
        return max(20, width - 2)

    def set_headers(self, headers) -> None:
        """New columns (a header line break puts ``[unit]`` under the name); no rows."""
        self._headers = list(headers)
        self._text_rows = []
        self.refit()

    def clear_rows(self) -> None:
        self._text_rows = []
        self.clear()

    def set_text_rows(self, rows, keys=None) -> None:
        """Every row at once (one fit), with their keys if given."""
        n = len(self._headers)
        rows = list(rows)
        keys = list(keys) if keys is not None else [None] * len(rows)
        self._text_rows = [(k, (list(r) + [""] * n)[:n]) for k, r in zip(keys, rows)]
        self.refit()

    def add_text_row(self, cells, key: str | None = None) -> None:
        n = len(self._headers)
        cells = (list(cells) + [""] * n)[:n]
        self._text_rows.append((key, cells))
        if len(self.columns) != n or any(len(c) > w for c, w in zip(cells, self._longest)):
            self.refit()
        else:
            self.add_row(*(Text(shorten(c, w)) for c, w in zip(cells, self._widths)), key=key)

    def update_text_cell(self, key: str, index: int, text: str) -> None:
        for k, cells in self._text_rows:
            if k == key:
                cells[index] = text
        if len(text) > self._longest[index]:
            self.refit()
        else:
            self.update_cell(key, str(index), Text(shorten(text, self._widths[index])))

    def refit(self) -> None:
        """Size the columns from every cell and header for the present width."""
        rows = [cells for _, cells in self._text_rows]
        widths = column_widths(self._headers, rows, self.available(), 2 * self.cell_padding)
        row = self.cursor_coordinate.row
        self.clear(columns=True)
        labels = [wrap_header(h, w) for h, w in zip(self._headers, widths)]
        self.header_height = max([self._least_header_height, *(label.count("\n") + 1 for label in labels)])
        for i, (label, width) in enumerate(zip(labels, widths)):
            self.add_column(Text(label), width=width, key=str(i))
        for key, cells in self._text_rows:
            self.add_row(*(Text(shorten(c, w)) for c, w in zip(cells, widths)), key=key)
        self._widths, self._fitted_for = widths, self.available()
        self._longest = [max([len(line) for line in h.split("\n")] + [len(c[i]) for c in rows])
                         for i, h in enumerate(self._headers)]
        if self.row_count:
            self.move_cursor(row=min(row, self.row_count - 1), animate=False)

    def on_resize(self) -> None:
        if self._headers and self.available() != self._fitted_for:
            self.refit()
