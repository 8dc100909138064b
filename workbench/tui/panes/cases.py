"""The case browser: every case file under the folders, its kind and last result."""

from __future__ import annotations

from pathlib import Path

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.widgets import DataTable, Static

from ..fit import clip
from ..store import CaseEntry, short_result


HEADERS = ("File", "Kind", "Last result", "Name")


def fit_widths(rows, header_widths, total: int, pad: int = 2) -> list[int]:
    """Column widths that fit ``total`` characters (``pad`` of each column's are its cell
    padding): kind and last result whole, the file and the name shortened (marked) when
    space runs out, the name keeping at least a third of what is left."""
    need = [max([h, *(len(r[i]) for r in rows)]) for i, h in enumerate(header_widths)]
    room = total - pad * len(need) - need[1] - need[2]
    if need[0] + need[3] <= room:
        return need
    name = max(min(need[3], room // 3), min(need[3], room - need[0]), 8)
    return [max(8, room - name), need[1], need[2], name]


class CaseTable(DataTable):
    # the table's own Enter selects the row; named here so the footer says what it does
    BINDINGS = [Binding("enter", "select_cursor", "Open")]


class CasesPane(Vertical):
    BINDINGS = [
        Binding("n", "app.new_case", "New"),
        Binding("c", "app.copy_case", "Copy"),
        Binding("f2", "app.rename_case", "Rename"),
    ]

    def compose(self) -> ComposeResult:
        table = CaseTable(id="case-table", cursor_type="row", zebra_stripes=True)
        table.add_columns(*HEADERS)
        yield table
        yield Static("", id="case-detail", markup=False)

    def show(self, entries: list[CaseEntry], history, select: Path | None = None) -> None:
        table = self.query_one(DataTable)
        current = self.selected_path() if select is None else select
        table.clear(columns=True)  # columns too: their widths follow the cut cells
        table.add_columns(*HEADERS)
        self._entries = {str(e.path): e for e in entries}
        self._shown = (entries, history)
        rows = [(e.rel or e.path.name, e.kind, short_result(history.last(e.path)), e.name) for e in entries]
        # the table's width less its vertical scroll bar (there as soon as the rows outgrow it)
        width = (self.size.width or self.app.size.width) - table.styles.scrollbar_size_vertical
        widths = fit_widths(rows, (len(h) for h in HEADERS), width, 2 * table.cell_padding)
        for e, cells in zip(entries, rows):
            cut = [clip(c, w) for c, w in zip(cells, widths)]
            table.add_row(*map(Text, cut), key=str(e.path))  # Text: names are not markup
        if current is not None and str(current) in self._entries:
            table.move_cursor(row=table.get_row_index(str(current)))
        self._detail()

    def selected_path(self) -> Path | None:
        table = self.query_one(DataTable)
        if not table.row_count:
            return None
        key = table.coordinate_to_cell_key(table.cursor_coordinate).row_key
        return Path(key.value)

    def selected_entry(self) -> CaseEntry | None:
        path = self.selected_path()
        return getattr(self, "_entries", {}).get(str(path)) if path else None

    def on_resize(self) -> None:
        if getattr(self, "_shown", None):
            self.show(*self._shown)

    def on_data_table_row_highlighted(self, event: DataTable.RowHighlighted) -> None:
        self._detail()

    async def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        event.stop()
        await self.app.run_action("open_selected")

    def _detail(self) -> None:
        e = self.selected_entry()
        detail = self.query_one("#case-detail", Static)
        if e is None:
            detail.update("No case files here: n creates one from a template.")
        elif e.error:
            detail.update(f"{e.path}\n{e.error}")
        else:
            c = e.summary
            extra = f"  ·  level 1: {c.vary} variables" if c.vary is not None else ""
            detail.update(f"{c.name}\n{e.path}  ·  {e.kind}  ·  {c.stages} stage(s){extra}\n"
                          f"{c.description}\n{c.reference}".rstrip())
