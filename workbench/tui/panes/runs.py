"""Runs: the queue, the progress of the running job and its live one-line summary.

The summary table has the CLI's columns (RUN, flag, N, ERROR, TIME, then X and Y by
quantity name with units) and cells, both from :mod:`workbench.report`.
"""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widgets import DataTable, Log, ProgressBar, Static

from ..jobs import RunJob
from .fit_table import FitTable


class RunsPane(Vertical):
    BINDINGS = [Binding("ctrl+g", "app.cancel_run", "Cancel")]  # the app's key, listed here
    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.shown: RunJob | None = None  # the job whose summary is in the table
        self.pinned = False  # the user picked a job: do not follow the newest

    def compose(self) -> ComposeResult:
        jobs = FitTable(id="jobs", cursor_type="row")
        jobs.set_headers(("#", "Status", "Progress", "Error tau", "Wall s", "Case"))
        yield jobs
        with Horizontal(id="progress-row"):
            yield ProgressBar(total=1, show_eta=False, id="progress")
            yield Static("No runs yet: Ctrl+R runs the open case.", id="progress-label", markup=False)
        yield FitTable(id="summary", zebra_stripes=True, header_height=2)
        yield Log(id="points-log", highlight=False)  # sweeps and level 2: one line per solution

    def on_mount(self) -> None:
        self.query_one("#points-log", Log).display = False
        self.set_interval(0.5, self._tick)

    # -- queue ---------------------------------------------------------------------
    def add_job(self, job: RunJob) -> None:
        table = self.query_one("#jobs", FitTable)
        table.add_text_row(self._job_cells(job), key=str(job.id))
        if not self.pinned:
            table.move_cursor(row=table.row_count - 1)  # the newest job in view
            self.show_job(job)

    def update_job(self, job: RunJob) -> None:
        table = self.query_one("#jobs", FitTable)
        for i, value in enumerate(self._job_cells(job)):
            table.update_text_cell(str(job.id), i, value)
        if job is self.shown:
            self._progress(job)

    @staticmethod
    def _job_cells(job: RunJob):
        tau = f"{job.tau:.3g}" if job.tau is not None else ""
        wall = f"{job.elapsed:.2f}" if job.started else ""
        return (str(job.id), job.status, job.progress().text, tau, wall, job.case.name)

    # -- the shown job ---------------------------------------------------------------
    def show_job(self, job: RunJob) -> None:
        self.shown = job
        self.query_one("#summary", FitTable).set_headers(())
        for rec in job.records:
            self._add_record(rec)
        log = self.query_one("#points-log", Log)
        log.clear()
        for item in job.points:
            self._add_point(item)
        log.display = bool(job.points or job.notes)
        self._progress(job)

    def add_record(self, job: RunJob, rec) -> None:
        if job is not self.shown and not self.pinned:
            self.show_job(job)
            return
        if job is self.shown:
            from ...runners.result import RunRecord  # loaded by then: the run reported this record

            if isinstance(rec, RunRecord):
                self._add_record(rec)
            else:
                self._add_point(rec)
            self._progress(job)

    def _add_record(self, rec) -> None:
        from ... import report  # numpy: loaded by the first run, not when the app opens

        table = self.query_one("#summary", FitTable)
        if not table.headers:
            # "name [unit]" on two lines: the columns are as wide as their numbers
            table.set_headers((h or "flag").replace(" [", "\n[") for h in report.summary_header(rec))
        # (the nested solutions of a sweep may vary other quantities: cells beyond the
        # first record's columns are left out, missing ones are blank)
        table.add_text_row(report.summary_row(rec))
        table.move_cursor(row=table.row_count - 1)  # follow the iteration

    def _add_point(self, item) -> None:
        from ... import report

        log = self.query_one("#points-log", Log)
        log.display = True
        if hasattr(item, "parameters") and hasattr(report, "yields_line"):
            log.write_line(report.yields_line(item))
        else:
            log.write_line(getattr(item, "text", str(item)))

    def _progress(self, job: RunJob) -> None:
        p = job.progress()
        bar = self.query_one(ProgressBar)
        if p.fraction is None:
            bar.update(total=None)  # indeterminate: nothing known to measure against
        else:
            bar.update(total=1000, progress=round(1000 * p.fraction))
        tau = f"  ·  tau {job.tau:.4g}" if job.tau is not None and "tau" not in p.text else ""
        runs = f"  ·  {len(job.records)} runs" if job.records else ""
        text = f"#{job.id} {job.status}  ·  {p.text}{runs}{tau}  ·  {job.elapsed:.1f} s"
        if job.done and job.result is not None:
            text += f"\n{job.result.message}"
        elif job.error:
            text += f"\n{job.error}"
        self.query_one("#progress-label", Static).update(text)

    def _tick(self) -> None:
        """The clock of a running job ticks, records or not (the first compile takes long)."""
        running = self.running
        for job in running:
            self.update_job(job)
        if running and hasattr(self.app, "_status"):
            self.app._status()

    @property
    def running(self) -> list[RunJob]:
        return [j for j in getattr(self.app, "jobs", ()) if j.status == "running"]

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        if event.data_table.id == "jobs":
            event.stop()
            self.app.select_job(int(event.row_key.value))

    def selected_job_id(self) -> int | None:
        table = self.query_one("#jobs", FitTable)
        if not table.row_count:
            return None
        return int(table.coordinate_to_cell_key(table.cursor_coordinate).row_key.value)
