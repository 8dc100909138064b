"""Fixtures for the TUI tests: a private copy of the cases, a headless app driver, the
rendered screen as text, and a runner that can be held at a chosen run (deterministic
cancel and queue tests, no timing)."""

from __future__ import annotations

import asyncio
import io
import shutil
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE1 = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"


@pytest.fixture
def case_dir(tmp_path, monkeypatch):
    """``cases/`` in a temporary folder that is the working directory, so the app's
    messages name ``cases/<file>`` exactly as ``workbench validate cases/<file>`` does."""
    folder = tmp_path / "cases"
    folder.mkdir()
    shutil.copy(EXAMPLE1, folder / EXAMPLE1.name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))  # never the developer's history
    return Path("cases")


def drive(app, script, size=(100, 30)):
    """Run ``await script(pilot)`` against the app, headless, at a fixed terminal size."""

    async def main():
        async with app.run_test(size=size) as pilot:
            await pilot.pause()
            return await script(pilot)

    return asyncio.run(main())


async def wait_until(pilot, condition, timeout=60.0):
    """Let the app work until ``condition()`` holds (a worker result, a message)."""
    loop = asyncio.get_running_loop()
    end = loop.time() + timeout
    while not condition():
        if loop.time() > end:
            raise AssertionError("timed out waiting for the app")
        await pilot.pause(0.05)


async def finish_runs(pilot):
    """Wait for the run workers, then for the messages they posted."""
    await pilot.app.workers.wait_for_complete()
    await wait_until(pilot, lambda: all(j.done for j in pilot.app.jobs))
    await pilot.pause()


def screen_text(app) -> str:
    """The screen as plain text, the way a terminal of ``app.size`` shows it."""
    from rich.console import Console

    width, height = app.size
    console = Console(width=width, height=height, file=io.StringIO(), record=True, color_system=None,
                      legacy_windows=False)
    console.print(app.screen._compositor.render_update(full=True, screen_stack=app._background_screens))
    return console.export_text()


class HeldRunner:
    """The real runner, held after one-line record ``hold_at`` until ``release()``.

    The worker thread waits inside the observer, so the test can press keys (cancel,
    queue another run) at a known point of the iteration.
    """

    def __init__(self, hold_at: int = 1):
        self.hold_at = hold_at
        self.reached = threading.Event()
        self._go = threading.Event()
        self.holds = 0

    def release(self):
        self._go.set()

    def __call__(self, case, registry, observer, should_stop):
        from workbench.runners import run

        def held(rec):
            observer(rec)
            if getattr(rec, "run", None) == self.hold_at and self.holds == 0:
                self.holds += 1
                self.reached.set()
                self._go.wait(60)

        return run(case, registry, held, should_stop)


@pytest.fixture
def held_runner():
    runner = HeldRunner()
    yield runner
    runner.release()  # never leave a worker thread waiting


class _Tools:
    drive = staticmethod(drive)
    wait_until = staticmethod(wait_until)
    finish_runs = staticmethod(finish_runs)
    screen_text = staticmethod(screen_text)


@pytest.fixture(scope="session")
def tui():
    """The helpers above, for the test modules (conftest is not imported by name)."""
    return _Tools
