"""The Textual workbench: browse cases, edit them with validation, run them in worker
threads through the runner API the CLI uses, and read the results, the full output and
the plots.

``make_app(paths, registry, runner, history_path)`` builds the app for ``workbench tui``,
``python -m workbench`` and the tests alike. The app holds no physics: runs go through
``workbench.runners.run`` (or the ``runner`` given), reports through
``workbench.report``, validation through ``workbench.case.loads_case``.
"""

from __future__ import annotations

import functools
import inspect
from pathlib import Path
from typing import Callable, Iterable

from textual.app import App, ComposeResult, SystemCommand
from textual.binding import Binding
from textual.css.query import NoMatches
from textual.widgets import DataTable, Footer, Input, Static, TabbedContent, TabPane, TextArea

from ..errors import WorkbenchError
from ..registry import default_registry
from . import store, yamledit
from .export import MISSING, export, slug
from .jobs import RunJob, execute
from .messages import RunFinished, RunProgress
from .modals import MODAL_CSS, ConfirmModal, ErrorModal, FormModal, HelpModal
from .panes.cases import CasesPane
from .panes.editor import DocumentChanged, EditorPane
from .panes.plots import PlotsPane
from .panes.plugins import PluginsPane
from .panes.results import OutputPane, ResultsPane
from .panes.runs import RunsPane
from .templates import TEMPLATES, render

TABS = (("cases", "Cases"), ("edit", "Edit"), ("runs", "Runs"), ("results", "Results"),
        ("output", "Output"), ("plots", "Plots"), ("plugins", "Plugins"))

CSS = MODAL_CSS + """
#main { height: 1fr; }
#status { height: 1; background: $boost; color: $text-muted; padding: 0 1; }
TabPane { padding: 0; }
.section-title { text-style: bold; color: $accent; margin-top: 1; }
.note { color: $text-muted; }

#case-table { height: 1fr; }
#case-detail { height: auto; max-height: 6; border-top: solid $primary-darken-2; padding: 0 1;
               color: $text-muted; }

#doc-title { height: 1; padding: 0 1; text-style: bold; }
#edit-tabs { height: 1fr; }
#validation { height: auto; max-height: 4; padding: 0 1; color: $success; }
#validation.-error { color: $error; text-style: bold; }
#yaml { height: 1fr; }
CaseForm { height: 1fr; padding: 0 1; }
CaseForm .fgrid { grid-size: 2; grid-columns: 24 1fr; grid-rows: 1; height: auto; }
CaseForm .flabel { width: 100%; }
CaseForm .frow { height: 1; }
CaseForm .frow Select { width: 1fr; }
CaseForm Checkbox { width: 1fr; }
CaseForm .frow Button { margin-left: 1; }
CaseForm .-held { background: $error 40%; }  /* not Input's own -invalid, which it resets on blur */

#jobs { height: auto; min-height: 4; max-height: 35%; }
#progress-row { height: auto; padding: 0 1; }
#progress { width: auto; margin-right: 2; }
#progress-label { width: 1fr; }
#summary { height: 1fr; }
#summary { min-height: 5; }
#points-log { height: auto; max-height: 25%; border-top: solid $primary-darken-2; }

#result-head { padding: 0 1; }
OutputPane { height: 1fr; }
#full-output { height: 1fr; }
#values, #history { height: auto; max-height: 14; }

PlotsPane { grid-size: 2 2; grid-columns: 1fr 1fr; grid-rows: 1fr 1fr; }
#plot-trajectory { row-span: 2; }

#plugin-tree { width: 30; }
#plugin-detail { width: 1fr; padding: 0 1; }
"""


def run_case(case, registry=None, observer=None, should_stop=None):
    """``workbench.runners.run``, imported by the first run: the engine and its compiled
    kernels load then, not when the app opens."""
    from ..runners import run

    return run(case, registry, observer, should_stop)


def guarded(title: str):
    """Show a failure of an action as a modal with its message, never a traceback."""

    def wrap(fn):
        if inspect.iscoroutinefunction(fn):
            @functools.wraps(fn)
            async def run_async(self, *a, **kw):
                try:
                    return await fn(self, *a, **kw)
                except Exception as exc:
                    self.show_error(title, exc)
            return run_async

        @functools.wraps(fn)
        def run_sync(self, *a, **kw):
            try:
                return fn(self, *a, **kw)
            except Exception as exc:
                self.show_error(title, exc)
        return run_sync

    return wrap


class WorkbenchApp(App):
    TITLE = "Trajectory workbench"
    CSS = CSS
    BINDINGS = [
        Binding("ctrl+r", "run", "Run", priority=True),
        # Cancel and Export work everywhere; the footer lists them in Runs and Plots (80 columns)
        Binding("ctrl+g", "cancel_run", "Cancel", priority=True, show=False),
        Binding("ctrl+s", "save", "Save", priority=True),
        Binding("ctrl+e", "export_plots", "Export", show=False),
        Binding("f1", "help", "Help"),
        Binding("question_mark", "help", "Help", show=False),
        Binding("escape", "leave_input", "Leave field", show=False),
        # the digits switch tabs wherever the focus is not in text entry (Esc leaves a field)
        *[Binding(str(i + 1), f"show_tab('{tab}')", "Tabs" if i == 0 else label, show=i == 0,
                  key_display="1-7" if i == 0 else None) for i, (tab, label) in enumerate(TABS)],
    ]

    def __init__(self, paths: Iterable = ("cases",), registry=None, runner: Callable | None = None,
                 history_path: Path | None | str = "default") -> None:
        super().__init__()
        self.folders = [Path(p) for p in paths] or [Path("cases")]
        self.registry = registry or default_registry()
        self.runner = runner or run_case  # tests pass a wrapped runner; the app has no other
        self.history = store.History(store.default_history_path() if history_path == "default" else history_path)
        self.entries: list[store.CaseEntry] = []
        self.jobs: list[RunJob] = []
        self.result_job: RunJob | None = None  # the job Results, Output and Plots show

    # -- layout --------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        with TabbedContent(id="main"):
            with TabPane("1 Cases", id="cases"):
                yield CasesPane(id="cases-pane")
            with TabPane("2 Edit", id="edit"):
                yield EditorPane(self.registry, id="editor")
            with TabPane("3 Runs", id="runs"):
                yield RunsPane(id="runs-pane")
            with TabPane("4 Results", id="results"):
                yield ResultsPane(id="results-pane")
            with TabPane("5 Output", id="output"):
                yield OutputPane(id="output-pane")
            with TabPane("6 Plots", id="plots"):
                yield PlotsPane(id="plots-pane")
            with TabPane("7 Plugins", id="plugins"):
                yield PluginsPane(self.registry, id="plugins-pane")
        yield Static("", id="status", markup=False)
        yield Footer(compact=True)

    def on_mount(self) -> None:
        self.rescan()
        self.main_screen.query_one("#output-pane", OutputPane).show(None)
        self.main_screen.query_one("#case-table", DataTable).focus()
        self._status()

    @property
    def main_screen(self):
        """The screen of the tabs, whatever is on top of it: a run that ends or an export
        while a modal or the help screen is shown still finds its panes (App.query_one
        would search the modal)."""
        return self.screen_stack[0]

    @property
    def editor(self) -> EditorPane:
        return self.main_screen.query_one("#editor", EditorPane)

    @property
    def cases(self) -> CasesPane:
        return self.main_screen.query_one("#cases-pane", CasesPane)

    @property
    def runs(self) -> RunsPane:
        return self.main_screen.query_one("#runs-pane", RunsPane)

    def notify(self, message: str, *, title: str = "", severity="information", timeout=None,
               markup: bool = False) -> None:
        # case names and loader messages are text, not markup ("[kg s/m]" is no style)
        super().notify(message, title=title, severity=severity, timeout=timeout, markup=markup)

    def show_error(self, title: str, exc) -> None:
        message = str(exc) if isinstance(exc, (WorkbenchError, OSError)) else f"{type(exc).__name__}: {exc}"
        self.push_screen(ErrorModal(title, message))

    def action_leave_input(self) -> None:
        """Esc in a text field: the focus goes to the form (or pane) around it, where the
        tab digits and the pane's keys work again; the text stays as typed."""
        focused = self.focused
        if isinstance(focused, (Input, TextArea)):
            for node in focused.ancestors:
                if getattr(node, "can_focus", False) and node.display:
                    node.focus()
                    return
            self.set_focus(None)

    def action_help(self) -> None:
        self.push_screen(HelpModal(help_text()))

    def action_show_tab(self, tab: str) -> None:
        self.main_screen.query_one("#main", TabbedContent).active = tab
        focus = {"cases": "#case-table", "edit": "#form", "runs": "#summary", "results": "#values",
                 "output": "#full-output", "plots": "#plots-pane", "plugins": "#plugin-tree"}.get(tab)
        # move the focus into the shown tab: a focused widget left in a hidden tab pulls
        # its tab back to the front
        self.main_screen.query_one(focus or "#main > ContentTabs").focus()

    def _status(self) -> None:
        ed = self.editor
        parts = []
        if ed.path is not None:
            state = "invalid" if ed.error else "valid"
            kind = store.mode_label(ed.case.mode) if ed.case else "?"
            parts.append(f"{ed.path.name} [{kind}, {state}{', modified' if ed.modified else ''}]")
        running = [j for j in self.jobs if j.status == "running"]
        queued = [j for j in self.jobs if j.status == "queued"]
        if running:
            j = running[0]
            parts.append(f"running #{j.id}: {j.progress().text}, {j.elapsed:.0f} s")
        if queued:
            parts.append(f"{len(queued)} queued")
        parts.append("F1 keys · Ctrl+P commands")
        self.main_screen.query_one("#status", Static).update("  ·  ".join(parts))

    def on_document_changed(self, event: DocumentChanged) -> None:
        try:
            self._status()
        except NoMatches:  # posted while the app closes
            pass

    # -- cases -----------------------------------------------------------------------
    def rescan(self, select: Path | None = None) -> None:
        self.entries = store.discover(self.folders, self.registry)
        self.cases.show(self.entries, self.history, select)

    def _target_folder(self) -> Path:
        e = self.cases.selected_entry()
        if e is not None:
            return e.path.parent
        first = self.folders[0]  # a folder (created on write if new), or a case file given
        return first.parent if first.is_file() else first

    async def action_open_selected(self) -> None:
        e = self.cases.selected_entry()
        if e is not None:
            await self.open_case(e.path)

    async def open_case(self, path: Path) -> None:
        ed = self.editor
        if ed.modified and ed.path != path:
            def answer(yes):
                if yes:
                    self.run_worker(self._open(path))
            self.push_screen(ConfirmModal(f"Discard the unsaved changes to {ed.path}?", "Discard"), answer)
            return
        await self._open(path)

    @guarded("Cannot open the case")
    async def _open(self, path: Path) -> None:
        if self.editor.path != path or not self.editor.modified:  # (re)read: the file may have changed
            await self.editor.load(path, path.read_text())
        if self.result_job is None:
            self.main_screen.query_one("#results-pane", ResultsPane).show(None, self.history.for_case(path))
        self.action_show_tab("edit")

    def _selected_or_open(self):
        """(path, text, name) of the case the browser or editor points at."""
        tab = self.main_screen.query_one("#main", TabbedContent).active
        e = self.cases.selected_entry()
        if tab != "cases" and self.editor.path is not None:
            ed = self.editor
            return ed.path, ed.text, ed.case.name if ed.case else ed.path.stem
        if e is None:
            raise WorkbenchError("select a case first")
        return e.path, e.path.read_text(), e.name

    @guarded("Cannot create the case")
    def _write_new(self, path: Path, text: str) -> None:
        if path.suffix not in (".yaml", ".yml"):
            path = path.with_suffix(".yaml")
        if path.exists():
            raise WorkbenchError(f"{path} exists already: choose another file name")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        self.rescan(select=path)
        self.notify(f"Created {path}")
        self.run_worker(self.open_case(path))

    def action_new_case(self) -> None:
        folder = self._target_folder()

        def done(answer):
            if answer:
                name = answer["Case name"] or "New case"
                file = answer["File name"] or slug(name) + ".yaml"
                self._write_new(folder / file, render(answer["choice"], name))

        self.push_screen(FormModal(f"New case in {folder}/", [("File name", "new_case.yaml"),
                                                              ("Case name", "New case")],
                                   choice=("Template", list(TEMPLATES)), ok="Create"), done)

    @guarded("Cannot copy the case")
    def action_copy_case(self) -> None:
        path, text, name = self._selected_or_open()

        def done(answer):
            if answer:
                new_text, _ = yamledit.set_scalar(text, ("name",), answer["Case name"] or name)
                self._write_new(path.parent / answer["File name"], new_text)

        self.push_screen(FormModal(f"Copy {path}", [("File name", f"{path.stem}_copy{path.suffix}"),
                                                    ("Case name", f"{name} (copy)")], ok="Copy"), done)

    @guarded("Cannot rename the case")
    def action_rename_case(self) -> None:
        path, _, name = self._selected_or_open()
        self.push_screen(FormModal(f"Rename {path}", [("File name", path.name), ("Case name", name)],
                                   ok="Rename"), lambda answer: answer and self._rename(path, name, answer))

    @guarded("Cannot rename the case")
    def _rename(self, path: Path, name: str, answer: dict) -> None:
        new = path.parent / (answer["File name"] or path.name)
        if new != path and new.exists():
            raise WorkbenchError(f"{new} exists already: choose another file name")
        text = path.read_text()
        if answer["Case name"] and answer["Case name"] != name:
            text, _ = yamledit.set_scalar(text, ("name",), answer["Case name"])
        path.rename(new)
        new.write_text(text)
        self.history.rename(path, new)
        ed = self.editor
        if ed.path == path:  # keep unsaved edits; take the new name into them
            ed.path = new
            edited, _ = yamledit.set_scalar(ed.text, ("name",), answer["Case name"] or name)
            ed.saved = text
            ed._set_text(edited if ed.modified else text)
        self.rescan(select=new)
        self.notify(f"Renamed to {new}")

    @guarded("Cannot save")
    def action_save(self) -> None:
        path = self.editor.save()
        self.rescan(select=path)
        if self.editor.error:
            self.notify(f"Saved {path}, but the case is invalid:\n{self.editor.error}", severity="warning",
                        timeout=8)
        else:
            self.notify(f"Saved {path}")

    # -- runs --------------------------------------------------------------------------
    @guarded("Cannot start the run")
    async def action_run(self) -> None:
        tab = self.main_screen.query_one("#main", TabbedContent).active
        e = self.cases.selected_entry()
        if tab == "cases" and e is not None and e.path != self.editor.path:
            await self.open_case(e.path)
            if self.editor.path != e.path:
                return  # waiting for "discard changes?"
        ed = self.editor
        if ed.path is None:
            self.notify("Open a case first (Cases tab, Enter).", severity="warning")
            return
        if ed.error is not None:
            self.notify(str(ed.error), title="Cannot run: the case is invalid", severity="error", timeout=10)
            return
        job = RunJob(len(self.jobs) + 1, ed.case, ed.path, ed.text)
        self.jobs.append(job)
        self.runs.add_job(job)
        if ed.modified:
            self.notify("Running the edited case (not saved yet).")
        self._start_next()
        self.action_show_tab("runs")
        self._status()

    def _start_next(self) -> None:
        """One run at a time: the compiled kernels hold the GIL, and runs queue in order."""
        if any(j.status == "running" for j in self.jobs):
            return
        job = next((j for j in self.jobs if j.status == "queued"), None)
        if job is None:
            return
        job.status = "running"
        self.runs.update_job(job)
        self.run_worker(functools.partial(self._work, job), thread=True, group="runs", exit_on_error=False,
                        name=f"run {job.id}", description=f"run #{job.id} {job.case.name}")

    def _work(self, job: RunJob) -> None:
        """In the worker thread: only post messages, never touch widgets."""
        execute(job, self.runner, self.registry, on_record=lambda j, rec: self.post_message(RunProgress(j, rec)))
        self.post_message(RunFinished(job))

    def on_run_progress(self, message: RunProgress) -> None:
        self.runs.update_job(message.job)
        self.runs.add_record(message.job, message.record)
        self._status()

    def on_run_finished(self, message: RunFinished) -> None:
        job = message.job
        if job.result is not None:
            self.history.add(store.headline_entry(job.path, job.result))
            self.cases.show(self.entries, self.history)
        self.runs.update_job(job)
        if not self.runs.pinned or self.runs.shown is job:
            self.show_result(job)
        if job.error:
            self.push_screen(ErrorModal(f"Run #{job.id} of {job.case.name} failed", job.error))
        else:
            h = job.result.headline()
            extra = f", payload ratio {h['payload_ratio']:.7f}" if h else ""
            severity = "information" if job.result.converged else "warning"
            self.notify(f"{job.case.name}: {job.status} after {job.result.runs} runs{extra}",
                        title=f"Run #{job.id}", severity=severity)
        self._start_next()
        self._status()

    @guarded("Cannot show the result")
    def show_result(self, job: RunJob) -> None:
        self.result_job = job
        self.main_screen.query_one("#results-pane", ResultsPane).show(job, self.history.for_case(job.path) if job.path else [])
        self.main_screen.query_one("#output-pane", OutputPane).show(job)
        self.main_screen.query_one("#plots-pane", PlotsPane).show_result(job.case, job.result)

    def select_job(self, job_id: int) -> None:
        job = next(j for j in self.jobs if j.id == job_id)
        self.runs.pinned = True
        self.runs.show_job(job)
        if job.done:
            self.show_result(job)

    def action_cancel_run(self) -> None:
        picked = self.runs.selected_job_id()
        job = next((j for j in self.jobs if j.id == picked and not j.done), None)
        job = job or next((j for j in self.jobs if j.status == "running"), None)
        if job is None:
            self.notify("No run to cancel.", severity="warning")
            return
        job.cancel()
        self.runs.update_job(job)
        self.notify(f"Cancelling run #{job.id} after the current trajectory; the best one is kept.")

    # -- plots -------------------------------------------------------------------------
    def action_export_plots(self) -> None:
        job = self.result_job
        if job is None or job.result is None:
            self.notify("Run a case first: the plots export the shown result.", severity="warning")
            return

        def done(answer):
            if answer:
                self._export(job, answer["Folder"] or "results/plots", answer["choice"])

        self.push_screen(FormModal("Export the plots (matplotlib)", [("Folder", "results/plots")],
                                   choice=("Format", ["png", "svg"]), ok="Export"), done)

    def _export(self, job: RunJob, folder: str, fmt: str) -> list[Path] | None:
        from . import plotdata  # numpy: loaded by the first plot, not when the app opens

        stem = slug(job.path.stem if job.path else job.case.name)
        try:
            shown = self.main_screen.query_one("#plots-pane", PlotsPane).points
            paths = export(plotdata.specs(job.case, job.result, shown), folder, stem, fmt)
        except WorkbenchError as exc:
            title = "matplotlib is not installed" if str(exc) == MISSING else "Export failed"
            self.push_screen(ErrorModal(title, str(exc)))
            return None
        except Exception as exc:
            self.show_error("Export failed", exc)
            return None
        self.notify(f"Wrote {len(paths)} files: " + ", ".join(str(p) for p in paths), timeout=8)
        return paths

    # -- commands and quitting -----------------------------------------------------------
    def get_system_commands(self, screen) -> Iterable[SystemCommand]:
        yield from super().get_system_commands(screen)
        yield SystemCommand("Run the open case", "Queue a run of the case in the editor (Ctrl+R)", self.action_run)
        yield SystemCommand("Cancel the run", "Stop after the current trajectory, keep the best (Ctrl+G)",
                            self.action_cancel_run)
        yield SystemCommand("Save the case", "Write the editor's YAML to its file (Ctrl+S)", self.action_save)
        yield SystemCommand("Export plots", "PNG or SVG files of the shown result (matplotlib)",
                            self.action_export_plots)
        yield SystemCommand("New case from a template", "In the selected case's folder", self.action_new_case)
        yield SystemCommand("Copy the case", "A new file from the selected or open case", self.action_copy_case)
        yield SystemCommand("Rename the case", "File name and case name", self.action_rename_case)
        yield SystemCommand("Rescan the case folders", ", ".join(map(str, self.folders)), self.rescan)
        for i, (tab, label) in enumerate(TABS):
            yield SystemCommand(f"Show {label}", f"Tab {i + 1}", functools.partial(self.action_show_tab, tab))

    async def action_quit(self) -> None:
        if self.editor.modified:
            def answer(yes):
                if yes:
                    self._quit_cancelling_runs()
            self.push_screen(ConfirmModal(f"Quit without saving {self.editor.path}?", "Quit"), answer)
            return
        self._quit_cancelling_runs()

    def _quit_cancelling_runs(self) -> None:
        for job in self.jobs:  # a running level 1 stops at its next trajectory
            job.cancel()
        self.exit()


def help_text() -> str:
    """The keys of the app, by where they work (the help screen, F1)."""
    return "\n".join([
        "Everywhere",
        "  1-7          show a tab (Cases, Edit, Runs, Results, Output, Plots, Plugins)",
        "               (not while typing in a field: Esc leaves the field first)",
        "  Tab, Shift+Tab  next, previous control",
        "  Esc          leave a text field (the text stays); close a dialog",
        "  Ctrl+R       run the open case          Ctrl+G  cancel the run (the best is kept)",
        "  Ctrl+S       save the case              Ctrl+E  export the plots (PNG, SVG)",
        "  Ctrl+P       command palette            F1, ?   this help",
        "  Ctrl+Q       quit (asks if the case has unsaved changes)",
        "",
        "Cases",
        "  Enter        open the case              n  new from a template",
        "  c            copy the case              F2 rename",
        "",
        "Edit",
        "  Ctrl+T       form / YAML editor         F8 go to the error line",
        "  A field takes a value only if the case loads with it; otherwise the text stays",
        "  in the field, marked, with the loader's message, and the case keeps its value.",
        "",
        "Runs",
        "  Enter        show the picked run's summary and results",
    ])


def make_app(paths: Iterable = ("cases",), registry=None, runner: Callable | None = None,
             history_path: Path | None | str = "default") -> WorkbenchApp:
    """The app on these case folders (``history_path=None``: keep no history file)."""
    return WorkbenchApp(paths, registry, runner, history_path)


def main(paths=("cases",)) -> int:
    app = make_app(paths)
    app.run()
    return app.return_code or 0


__all__ = ["WorkbenchApp", "make_app", "main"]
