"""Messages the run worker posts to the app (``post_message`` is thread-safe; widgets
are touched only by the handlers, on the UI thread)."""

from __future__ import annotations

from textual.message import Message

from .jobs import RunJob


class RunProgress(Message):
    """A one-line record of a running job arrived (the runner's observer was called)."""

    def __init__(self, job: RunJob, record) -> None:
        super().__init__()
        self.job, self.record = job, record


class RunFinished(Message):
    """A job ended: converged, not converged, cancelled or failed (``job.error``)."""

    def __init__(self, job: RunJob) -> None:
        super().__init__()
        self.job = job
