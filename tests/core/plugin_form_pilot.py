"""A Textual pilot of the case form, run by the plugin-install test with the fresh
environment's Python: opens the first case of a folder, reads the form's fields, types a
new value into the plugin section's field, and prints what it saw as JSON."""

import asyncio
import json
import sys

from workbench.tui.app import make_app
from workbench.tui.panes.editor import CaseForm


async def main(folder):
    app = make_app([folder], history_path=None)
    async with app.run_test(size=(110, 40)) as pilot:
        await pilot.pause()
        await pilot.press("enter")  # open the highlighted case
        await pilot.pause()
        form = app.query_one(CaseForm)
        fields = {f.key: {"unit": f.unit, "value": f.value, "kind": f.kind, "choices": list(f.choices)}
                  for f in form.fields.values()}
        titles = [str(w.content) for w in form.query(".section-title")]
        control = form.control_for("eclipses.limit")
        control.focus()
        control.value = "35 min"
        await pilot.pause()
        await pilot.pause(0.3)
        text = app.editor.text
        error = None if app.editor.error is None else str(app.editor.error)
        mode = app.editor.case.mode if app.editor.case else None
    print(json.dumps({"fields": fields, "titles": titles, "edited": "limit: 35 min" in text, "error": error,
                      "mode": mode}))


if __name__ == "__main__":
    asyncio.run(main(sys.argv[1]))
