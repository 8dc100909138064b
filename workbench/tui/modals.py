"""Small modal dialogs: an error message, a question, a few text fields, a choice.

Each is a ``ModalScreen`` whose result is what the user entered (None on Escape), so
callers use ``push_screen(modal, callback)`` and never wait on the UI thread.
"""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Button, Input, Label, Select, Static

MODAL_CSS = """
.modal { align: center middle; }
.modal > Vertical {
    width: 72; max-width: 95%; height: auto; max-height: 90%;
    border: thick $primary; background: $surface; padding: 0 1;
}
.modal .title { text-style: bold; margin-bottom: 1; }
.modal .message { margin-bottom: 1; }
.modal Horizontal.buttons { height: auto; align-horizontal: right; margin-top: 1; }
.modal Horizontal.buttons Button { margin-left: 1; }
.modal Label.field { margin-top: 1; }
ErrorModal > Vertical { border: thick $error; }
#help { width: 90; max-width: 100%; height: auto; max-height: 100%; border: thick $primary;
        background: $surface; padding: 0 1; }
"""


class _Modal(ModalScreen):
    BINDINGS = [Binding("escape", "dismiss_none", "Cancel")]

    def __init__(self) -> None:
        super().__init__(classes="modal")

    def action_dismiss_none(self) -> None:
        self.dismiss(None)


class ErrorModal(_Modal):
    """The message of a failure, never a traceback."""

    # focused by the screen when it becomes active (not in on_mount: a modal dismissed at once,
    # while the app is busy, may mount after its children have gone)
    AUTO_FOCUS = "#ok"

    def __init__(self, title: str, message: str) -> None:
        super().__init__()
        self.title_text, self.message = title, message

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Static(self.title_text, classes="title", markup=False)
            yield Static(self.message, classes="message", markup=False, id="error-message")
            with Horizontal(classes="buttons"):
                yield Button("OK", variant="error", id="ok")

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(None)


class ConfirmModal(_Modal):
    """A yes/no question; the result is True for yes."""

    AUTO_FOCUS = "#no"

    def __init__(self, question: str, yes: str = "Yes") -> None:
        super().__init__()
        self.question, self.yes = question, yes

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Static(self.question, classes="message", markup=False)
            with Horizontal(classes="buttons"):
                yield Button(self.yes, variant="warning", id="yes")
                yield Button("Cancel", id="no")

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id == "yes")


class HelpModal(_Modal):
    """The keys, by where they work (F1 or ?); Esc, Enter or F1 closes it."""

    BINDINGS = [Binding("escape,enter,f1,q", "dismiss_none", "Close")]

    def __init__(self, text: str) -> None:
        super().__init__()
        self.text = text

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help"):
            yield Static("Keys", classes="title", markup=False)
            yield Static(self.text, markup=False, id="help-text")


class FormModal(_Modal):
    """A title, text fields and optionally one choice; the result is
    ``{"choice": ..., field label: text, ...}``. Enter in the last field submits."""

    def __init__(self, title: str, fields: list[tuple[str, str]],
                 choice: tuple[str, list[str]] | None = None, ok: str = "OK") -> None:
        super().__init__()
        self.title_text, self.fields, self.choice, self.ok = title, fields, choice, ok

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Static(self.title_text, classes="title", markup=False)
            if self.choice:
                label, options = self.choice
                yield Label(label, classes="field")
                yield Select([(o, o) for o in options], value=options[0], allow_blank=False, id="choice")
            for i, (label, value) in enumerate(self.fields):
                yield Label(label, classes="field")
                yield Input(value, id=f"field-{i}")
            with Horizontal(classes="buttons"):
                yield Button(self.ok, variant="primary", id="ok")
                yield Button("Cancel", id="cancel")

    def on_mount(self) -> None:
        inputs = self.query(Input)
        if inputs:
            inputs.first().focus()

    def _result(self) -> dict:
        out = {label: self.query_one(f"#field-{i}", Input).value.strip()
               for i, (label, _) in enumerate(self.fields)}
        if self.choice:
            out["choice"] = self.query_one("#choice", Select).value
        return out

    def on_input_submitted(self, event: Input.Submitted) -> None:
        if event.input.id == f"field-{len(self.fields) - 1}":
            self.dismiss(self._result())
        else:
            self.focus_next()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(self._result() if event.button.id == "ok" else None)
