"""Results of a run: status and headline figures, the solution and the achieved values
by quantity name with units, the history of this case's runs, and (in its own tab) the
NBODY full-output blocks of the first and the converged trajectories."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Vertical, VerticalScroll
from textual.widgets import Log, Static

from ... import quantities as Q
from ..jobs import RunJob
from .fit_table import FitTable


def _unit(name: str) -> str:
    try:
        unit = Q.get(name).unit
    except KeyError:
        return ""
    return "" if unit == "1" else unit  # a ratio has no unit to print


def headline_text(job: RunJob) -> str:
    from ... import result_report  # numpy: loaded by the first result, not when the app opens

    r = job.result
    if r is None:
        return f"#{job.id} {job.case.name}: {job.status}\n{job.error or ''}".rstrip()
    return "\n".join([f"#{job.id} {result_report.title(job.case)}"]
                     + result_report.summary_lines(r, solution=False, points=False))


class ResultsPane(VerticalScroll):
    def compose(self) -> ComposeResult:
        yield Static("No results yet: run a case (Ctrl+R).", id="result-head", markup=False)
        values = FitTable(id="values", cursor_type="row", zebra_stripes=True)
        values.set_headers(("Quantity", "Role", "Value", "Target", "Unit"))
        yield values
        yield Static("History of this case", classes="section-title")
        hist = FitTable(id="history", cursor_type="row", zebra_stripes=True)
        hist.set_headers(("When", "Status", "Payload ratio", "Delta-v m/s", "Runs", "Trajectories", "Wall s"))
        yield hist

    def show(self, job: RunJob | None, history: list[dict]) -> None:
        from ... import report

        rows = []
        if job is not None:
            self.query_one("#result-head", Static).update(headline_text(job))
            r = job.result
            if r is not None:
                for name, v in r.solution.items():
                    rows.append((name, "solution", report.g(report.shown(name, v)), "", _unit(name)))
                for name, v in r.achieved.items():
                    t = r.targets.get(name)
                    rows.append((name, "achieved", report.g(report.shown(name, v)),
                                 report.g(report.shown(name, t)) if t is not None else "", _unit(name)))
        self.query_one("#values", FitTable).set_text_rows(rows)
        self.show_history(history)

    def show_history(self, history: list[dict]) -> None:
        rows = []
        for e in reversed(history):  # newest first
            pr, dv = e.get("payload_ratio"), e.get("delta_v")
            rows.append((e.get("when", ""), e.get("status", ""),
                         f"{pr:.7f}" if pr is not None else "", f"{dv:.3f}" if dv is not None else "",
                         str(e.get("runs", "")), str(e.get("trajectories", "")), f"{e.get('wall_s', 0):.2f}"))
        self.query_one("#history", FitTable).set_text_rows(rows)


class OutputPane(Vertical):
    """The printed full output, line for line as ``workbench run`` prints it (blank lines
    between blocks kept; wide lines scroll sideways, never clipped)."""

    def compose(self) -> ComposeResult:
        yield Log(id="full-output", highlight=False)

    def show(self, job: RunJob | None) -> None:
        log = self.query_one(Log)
        log.clear()
        if job is None or job.result is None:
            self.lines = ["No full output yet: run a case (Ctrl+R)."]
        else:
            self.lines = full_output_lines(job)
        # Log drops "" (it splits each line again): "\n" keeps the blank lines between blocks
        log.write_lines([line or "\n" for line in self.lines])
        log.scroll_home(animate=False)


def full_output_lines(job: RunJob) -> list[str]:
    from ... import report, result_report

    r = job.result
    lines: list[str] = []
    if r.points:
        lines += ["SOLUTIONS (sweep or level-2 points)", ""] + report.points_table(r.points) + [""]
    return lines + result_report.output_lines(job.case, r)[1:]
