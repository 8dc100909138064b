"""The case editor: a form generated from the plugins' options and the quantity
catalogue, and the YAML text itself, kept in step and validated as you type with the
loader that ``workbench validate`` uses (so the messages are the CLI's, word for word).

The text is the document: a form edit splices one value into it
(:mod:`workbench.tui.yamledit`), so the file's comments survive.
"""

from __future__ import annotations

from pathlib import Path

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Grid, Horizontal, Vertical, VerticalScroll
from textual.message import Message
from textual.widgets import Button, Checkbox, Input, Label, Select, Static, TabbedContent, TabPane, TextArea

from ...case import loads_case
from ...errors import WorkbenchError
from .. import formspec, yamledit
from ..formspec import Action, Field


class CaseForm(VerticalScroll):
    """Renders :func:`formspec.build` sections; reports edits, never edits text itself."""

    class Edited(Message):
        def __init__(self, field: Field, raw: str, final: bool) -> None:
            super().__init__()
            self.field, self.raw, self.final = field, raw, final

    class ActionChosen(Message):
        def __init__(self, action: Action, chosen: str | None) -> None:
            super().__init__()
            self.action, self.chosen = action, chosen

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.fields: dict[str, Field] = {}
        self.actions: dict[str, Action] = {}
        self.known: dict[str, str] = {}  # the value each control was last set to
        self.controls: dict[str, object] = {}  # by field id: no DOM queries per keystroke
        self.signature = None
        self.generation = 0
        self.held: dict[str, str] = {}  # field id -> the loader's message for text not written

    def watch_has_focus(self, _has_focus: bool) -> None:
        """Restyle the form alone (and its scroll bars) when it gains or loses the focus.
        Textual restyles the node and every descendant, here some 280 widgets, 0.3 s at each
        Esc or tab key; no rule, ours or Textual's, styles a descendant by the form's :focus."""
        self.app.stylesheet.update_nodes([self], animate=True)

    async def rebuild(self, sections) -> None:
        self.generation += 1
        g = self.generation
        self.fields, self.actions, self.known, self.controls, self.held = {}, {}, {}, {}, {}
        widgets = []
        for sec in sections:
            widgets.append(Static(sec.title, classes="section-title", markup=False))
            if sec.note:
                widgets.append(Static(sec.note, classes="note", markup=False))
            cells = []  # label, control, label, control, ...: one grid per section, no row containers
            for f in sec.fields:
                fid = f"f{g}-{len(self.fields)}"
                self.fields[fid] = f
                self.known[fid] = f.value
                unit = f" [{f.unit}]" if f.unit and f.unit != "1" else ""
                cells += [Label(f.label + unit, classes="flabel", markup=False), self._control(fid, f)]
            if cells:
                widgets.append(Grid(*cells, classes="fgrid"))
            for a in sec.actions:
                aid = f"a{g}-{len(self.actions)}"
                self.actions[aid] = a
                if a.choices:
                    widgets.append(Horizontal(
                        Select([(c, c) for c in a.choices], prompt="quantity…", id=f"{aid}-choice",
                               compact=True, classes="fchoice", type_to_search=False),
                        Button(a.label, id=aid, compact=True), classes="frow"))
                else:
                    widgets.append(Horizontal(Button(a.label, id=aid, compact=True), classes="frow"))
        async with self.batch():
            await self.remove_children()
            await self.mount_all(widgets)
        self.signature = formspec.signature(sections)

    def _control(self, fid: str, f: Field):
        tip = f.help + (f"  (default {f.default})" if f.default else "")
        if f.kind == "bool":
            w = Checkbox(value=f.value == "true", id=fid, compact=True)
        elif f.kind == "choice":
            options = list(f.choices) if f.value in f.choices or not f.value else [f.value, *f.choices]
            # no type-to-search: a closed choice is not text entry, the tab digits stay tab keys
            w = Select([(c, c) for c in options], value=f.value or Select.NULL, id=fid, compact=True,
                       allow_blank=not f.required, prompt=f.default or "(default)", type_to_search=False)
        else:
            w = Input(f.value, placeholder=f.default, id=fid, compact=True)
        w.tooltip = tip or None
        self.controls[fid] = w
        return w

    def _report(self, fid: str | None, raw: str, final: bool = False) -> None:
        f = self.fields.get(fid or "")
        if f is None or raw == self.known.get(fid):  # mounting posts Changed too: not an edit
            return
        self.known[fid] = raw
        self.post_message(self.Edited(f, raw, final))

    def on_input_changed(self, event: Input.Changed) -> None:
        event.stop()
        if event.value.strip():  # a blank field removes its key when you leave it
            self._report(event.input.id, event.value)

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        if not event.value.strip():
            self._report(event.input.id, "", final=True)

    def on_input_blurred(self, event: Input.Blurred) -> None:
        if not event.value.strip() and self.known.get(event.input.id or ""):
            self._report(event.input.id, "", final=True)

    def on_select_changed(self, event: Select.Changed) -> None:
        event.stop()
        if (event.select.id or "").endswith("-choice"):
            return
        self._report(event.select.id, "" if event.value is Select.NULL else str(event.value), True)

    def on_checkbox_changed(self, event: Checkbox.Changed) -> None:
        event.stop()
        self._report(event.checkbox.id, "true" if event.value else "false", True)

    def on_button_pressed(self, event: Button.Pressed) -> None:
        event.stop()
        action = self.actions.get(event.button.id or "")
        if action is None:
            return
        chosen = None
        if action.choices:
            value = self.query_one(f"#{event.button.id}-choice", Select).value
            if value is Select.NULL:
                self.app.notify("Choose a quantity first.", severity="warning")
                return
            chosen = str(value)
        self.post_message(self.ActionChosen(action, chosen))

    def mark_error(self, key: str | None) -> None:
        """Outline the fields the loader's error is about, and those holding text not written."""
        for fid, f in self.fields.items():
            self.controls[fid].set_class(fid in self.held or about(key, f), "-held")

    def field_id(self, f: Field) -> str | None:
        return next((fid for fid, g in self.fields.items() if g is f), None)

    def hold(self, f: Field, message: str) -> None:
        """The field keeps text the document did not take: marked, the message as its tooltip."""
        fid = self.field_id(f)
        if fid is not None:
            self.held.pop(fid, None)  # the latest last: the validation line shows it
            self.held[fid] = message
            self.controls[fid].tooltip = message

    def release(self, f: Field) -> None:
        fid = self.field_id(f)
        if fid is not None and self.held.pop(fid, None) is not None:
            tip = f.help + (f"  (default {f.default})" if f.default else "")
            self.controls[fid].tooltip = tip or None

    def control_for(self, key: str):
        """The control of the field with this loader key (tests, go-to-error)."""
        return next((self.controls[fid] for fid, f in self.fields.items() if f.key == key), None)


def about(key: str | None, f: Field) -> bool:
    """Whether a loader error at ``key`` is about field ``f`` (or a value inside it)."""
    return bool(key) and (key == f.key or key.startswith(f.key + ".") or key.startswith(f.key + "["))


class EditorPane(Vertical):
    BINDINGS = [
        Binding("f8", "goto_error", "Go to error"),
        Binding("ctrl+t", "toggle_view", "Form/YAML"),
    ]

    def __init__(self, registry, **kw) -> None:
        super().__init__(**kw)
        self.registry = registry
        self.path: Path | None = None
        self.text = ""
        self.saved = ""
        self.case = None
        self.error: WorkbenchError | None = None
        self._form_dirty = False

    def compose(self) -> ComposeResult:
        yield Static("No case open: pick one in Cases (Enter) or create one there (n).",
                     id="doc-title", markup=False)
        with TabbedContent(id="edit-tabs"):
            with TabPane("Form", id="form-tab"):
                yield CaseForm(id="form")
            with TabPane("YAML", id="yaml-tab"):
                yield _yaml_editor()
        yield Static("", id="validation", markup=False)

    # -- the document ------------------------------------------------------------------
    @property
    def modified(self) -> bool:
        return self.path is not None and self.text != self.saved

    async def load(self, path: Path, text: str) -> None:
        self.path, self.saved = path, text
        _highlight_yaml(self.query_one("#yaml", TextArea))
        self._set_text(text)
        await self.refresh_form()

    def _set_text(self, text: str, checked=None) -> None:
        self.text = text
        ta = self.query_one("#yaml", TextArea)
        if ta.text != text:
            ta.load_text(text)
        self.validate(checked)

    def check(self, text: str):
        """(case, error) of a text, loaded exactly as ``workbench validate PATH`` would."""
        file = str(self.path) if self.path else None
        try:
            return loads_case(text, file, self.registry), None
        except WorkbenchError as exc:
            return None, exc
        except Exception as exc:  # a loader bug on odd input: still a message
            return None, WorkbenchError(f"{file}: {type(exc).__name__}: {exc}")

    def validate(self, checked=None) -> None:
        """Validate the text (or take ``checked``, the (case, error) :meth:`check` gave for it)."""
        file = str(self.path) if self.path else None
        line = self.query_one("#validation", Static)
        self.case, self.error = checked or self.check(self.text)
        if self.error is None:
            c = self.case
            extra = f", level 1: {len(c.level1.vary)} variables" if c.level1 else ""
            line.update(f"✓ {file}: ok ({c.mode}, {len(c.stages)} stage(s){extra})")
        else:
            line.update(f"✗ {self.error}")
        form = self.query_one(CaseForm)
        if form.held:  # another field still holds text the case did not take: say so
            latest = list(form.held.values())[-1]
            more = f"; {len(form.held) - 1} more field(s) hold text not written" if len(form.held) > 1 else ""
            line.update(f"{line.content}\n✗ {latest}  (not written{more})")
        line.set_class(self.error is not None or bool(form.held), "-error")
        form.mark_error(getattr(self.error, "key", None))
        self._title()
        self.app.post_message(DocumentChanged())

    def _title(self) -> None:
        if self.path is None:
            return
        name = self.case.name if self.case else self.path.stem
        mark = "  [modified]" if self.modified else ""
        self.query_one("#doc-title", Static).update(f"{self.path}{mark}  ·  {name}")

    def save(self) -> Path:
        if self.path is None:
            raise WorkbenchError("no case is open")
        text = yamledit.clean(self.text)
        self.path.write_text(text)
        self.saved = text
        self._set_text(text)
        return self.path

    async def refresh_form(self) -> None:
        form = self.query_one(CaseForm)
        try:
            sections = formspec.build(self.text, self.registry, self.case)
        except Exception as exc:  # unparsable YAML: the form waits for the text to parse
            self.query_one("#validation", Static).update(f"✗ {self.error or exc}")
            return
        await form.rebuild(sections)
        form.mark_error(getattr(self.error, "key", None))
        self._form_dirty = False

    # -- events ------------------------------------------------------------------------
    async def on_case_form_edited(self, event: CaseForm.Edited) -> None:
        """Write a field's value into the document only if the loader takes it: text it
        rejects stays in the field, marked, with the loader's message, and the document
        keeps its last valid value (a field never writes a structural change either:
        :func:`yamledit.set_scalar`)."""
        form = self.query_one(CaseForm)
        f = event.field
        try:
            text, rewritten = formspec.set_field(self.text, f, event.raw, self.registry)
        except Exception as exc:
            self._hold(form, f, f"{f.key}: {exc}")
            return
        checked = self.check(text)
        error = checked[1]
        if error is not None and (self.error is None or about(getattr(error, "key", None), f)):
            self._hold(form, f, str(error))
            return
        form.release(f)
        await self._apply(text, rewritten, structural=event.final, checked=checked)

    def _hold(self, form: CaseForm, f: Field, message: str) -> None:
        form.hold(f, message)
        form.mark_error(getattr(self.error, "key", None))
        kept = yamledit.get(self.text, f.path)
        kept = "absent" if kept is None else repr(kept) if isinstance(kept, str) else kept
        line = self.query_one("#validation", Static)
        line.update(f"✗ {message}\n  not written: the case keeps {f.key} = {kept}")
        line.set_class(True, "-error")
        self.app.post_message(DocumentChanged())

    @property
    def held(self) -> list[str]:
        """Keys of the fields holding text the document did not take."""
        form = self.query_one(CaseForm)
        return [form.fields[fid].key for fid in form.held if fid in form.fields]

    async def on_case_form_action_chosen(self, event: CaseForm.ActionChosen) -> None:
        try:
            text, rewritten = formspec.apply_action(self.text, event.action, event.chosen)
        except Exception as exc:
            self.app.notify(f"{event.action.label}: {exc}", severity="error", title="Cannot apply")
            return
        await self._apply(text, rewritten, structural=True)

    async def _apply(self, text: str, rewritten: bool, structural: bool, checked=None) -> None:
        if rewritten:
            self.app.notify("This edit needed the file to be written out again: its comments "
                            "were dropped (undo by reopening without saving).", severity="warning")
        self._set_text(text, checked)
        if structural:
            sections = formspec.build(self.text, self.registry, self.case)
            if formspec.signature(sections) != self.query_one(CaseForm).signature:
                await self.query_one(CaseForm).rebuild(sections)
                self.query_one(CaseForm).mark_error(getattr(self.error, "key", None))

    def on_text_area_changed(self, event: TextArea.Changed) -> None:
        if event.text_area.text == self.text:
            return
        self.text = event.text_area.text
        self._form_dirty = True
        self.validate()

    async def on_tabbed_content_tab_activated(self, event: TabbedContent.TabActivated) -> None:
        if event.tabbed_content.id == "edit-tabs":
            event.stop()
            if event.pane.id == "form-tab" and self._form_dirty:
                await self.refresh_form()

    def action_toggle_view(self) -> None:
        tabs = self.query_one("#edit-tabs", TabbedContent)
        tabs.active = "yaml-tab" if tabs.active == "form-tab" else "form-tab"
        self.query_one("#yaml" if tabs.active == "yaml-tab" else "#form").focus()  # follow the view

    def action_goto_error(self) -> None:
        line = getattr(self.error, "line", None)
        if not line:
            self.app.notify("No error with a line number.", severity="information")
            return
        self.query_one("#edit-tabs", TabbedContent).active = "yaml-tab"
        ta = self.query_one("#yaml", TextArea)
        ta.cursor_location = (line - 1, 0)
        ta.focus()


class DocumentChanged(Message):
    """The open case's text or validity changed (status line, run availability)."""


def _yaml_editor() -> TextArea:
    # no language yet: the YAML grammar (tree-sitter) loads with the first case opened, not
    # at start-up (_highlight_yaml)
    return TextArea.code_editor("", id="yaml")


def _highlight_yaml(ta: TextArea) -> None:
    if ta.language is None:
        try:
            ta.language = "yaml"
        except Exception:  # no tree-sitter YAML grammar: plain text still edits fine
            pass
