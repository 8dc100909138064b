"""Monte Carlo studies: MAESTRO mode 4's machinery apart from the mission it simulates
(CR-132910 l. 4987-5120; inventory 2.4).

* :func:`draw` makes every random number of a study first, from one seeded numpy
  Generator (PCG64): the injection errors by BIGMAT's eigen-decomposition
  (:func:`workbench.dispersions.sample_states`), then per sample and burn the three
  standard normals and the uniform of MONTE's execution-error model. A sample is a pure
  function of its :class:`SampleTask`, so the results depend on the seed alone, not on the
  executor, the number of workers or the order in which the samples finish.
* :func:`run_samples` runs the samples in chunks on a study executor (:mod:`workbench.executors`):
  this process for one worker, a local process pool (forked on Linux) by default, or a
  Dask cluster by its scheduler's address. Each finished chunk is handed to ``on_chunk``
  at once (the CSV of samples is streamed from there). A stop request (Ctrl-C, SIGTERM:
  ``should_stop``) cancels the chunks not started and keeps those that finish; a worker of
  the local pool that dies ends the study with the samples returned so far.
* :func:`summary`, :func:`histogram` and :func:`probability` are the statistics of the
  samples (percentiles by numpy's linear interpolation; the probability's interval is
  Wilson's score interval at the study's level).
* :class:`MonteCarloResult` is the results contract of a study: its ``--csv`` is the
  table of samples, and its printed summary adds the statistics and text histograms.
"""

from __future__ import annotations

import csv
import io
import math
import multiprocessing
import os
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field

import numpy as np

from . import dispersions as dp
from .runners.result import Result

BURNS = 3  # draws per sample: the first and second midcourse, the retro


@dataclass(frozen=True)
class SampleTask:
    """One sample's random numbers (SI): the injection error (6: m, m/s), and per burn the
    standard normals (n0, n1, n2) and the uniform u of the execution errors."""

    index: int
    state_error: np.ndarray
    normals: np.ndarray  # (BURNS, 3)
    uniforms: np.ndarray  # (BURNS,)


def draw(covariance, n: int, seed: int, burns: int = BURNS) -> list[SampleTask]:
    """The ``n`` samples' random numbers from the seeded generator: all the injection errors
    (N(0, covariance), BIGMAT), then all the execution-error draws."""
    rng = np.random.default_rng(seed)
    dx = dp.sample_states(np.zeros(len(covariance)), covariance, n, rng)
    z = rng.standard_normal((n, burns, 3))
    u = rng.uniform(-0.5, 0.5, (n, burns))
    return [SampleTask(i, dx[i], z[i], u[i]) for i in range(n)]


# --- running the samples ----------------------------------------------------------------------
class _Inline:
    """Chunks run in this process when submitted (one worker): a stop request is seen
    between chunks."""

    def submit(self, fn, *args):
        f = Future()
        try:
            f.set_result(fn(*args))
        except Exception as exc:  # noqa: BLE001 - delivered through the future, as a pool would
            f.set_exception(exc)
        return f

    def shutdown(self, wait=True, cancel_futures=False):
        pass


def executor_of(executor: str | None, workers: int, chunks: int):
    """(executor, close, workers) for a study: the Dask cluster at a scheduler address
    (``executor``), else a local pool of ``workers`` processes (0: one per CPU; at most one
    per chunk; this process for one)."""
    from .executors import dask_executor, is_address

    if executor and is_address(executor):
        pool, close = dask_executor(executor)
        return pool, close, 0
    n = min(workers or os.cpu_count() or 1, max(chunks, 1))
    if n <= 1:
        return _Inline(), lambda: None, 1
    from .runners.grid import START_METHOD
    from .runners.workers import become_worker

    pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context(START_METHOD),
                               initializer=become_worker, initargs=(os.getpid(),))
    return pool, lambda: pool.shutdown(wait=True, cancel_futures=True), n


def chunked(tasks: list, size: int) -> list[list]:
    return [tasks[k:k + size] for k in range(0, len(tasks), size)]


def run_samples(fn, job, tasks: list[SampleTask], executor, should_stop=None, on_chunk=None,
                chunk: int = 0, workers: int = 1, failed=None) -> tuple[list, str, str]:
    """Run ``fn(job, chunk_of_tasks)`` -> list of records over ``tasks`` on ``executor``;
    (records in sample order, status, message). At most two chunks per worker are in
    flight, so a stop request leaves little to cancel. ``failed(task, reason)`` is the
    record of a sample whose chunk raised (the study goes on)."""
    should_stop = should_stop or (lambda: False)
    size = chunk or max(1, min(10, len(tasks) // max(4 * max(workers, 1), 1)))
    queue = chunked(tasks, size)
    ahead = 2 * max(workers, 1) if workers else 64  # Dask: the scheduler spreads them
    futures: dict[Future, list] = {}
    records: list = []
    status, message = "completed", ""

    def collect(f):
        part = futures.pop(f)
        try:
            got = f.result()
        except BrokenProcessPool:
            raise
        except Exception as exc:  # noqa: BLE001 - this chunk failed; the study goes on
            reason = f"the sample raised {type(exc).__name__}: {exc}"
            got = [failed(t, reason) for t in part] if failed else []
        records.extend(got)
        if on_chunk is not None:
            on_chunk(got)

    try:
        while queue or futures:
            while queue and len(futures) < ahead and not should_stop():
                part = queue.pop(0)
                futures[executor.submit(fn, job, part)] = part
            if not futures:
                break
            finished, _ = wait(list(futures), timeout=0.2, return_when=FIRST_COMPLETED)
            for f in sorted(finished, key=lambda f: futures[f][0].index):
                collect(f)
            if should_stop() and (queue or futures):
                queue = []
                for f in [f for f in futures if f.cancel()]:
                    futures.pop(f)
                for f in list(futures):  # the chunks being run finish and are kept
                    wait([f])
                    collect(f)
                status, message = "cancelled", "stopped on request"
    except BrokenProcessPool:
        status, message = "failed", "a worker process died; the study ended there"
    if status == "completed" and len(records) < len(tasks):  # stopped before a chunk was sent
        status, message = "cancelled", "stopped on request"
    records.sort(key=lambda r: r["index"])
    return records, status, message


# --- statistics --------------------------------------------------------------------------------
def summary(values, percentiles=(5.0, 50.0, 95.0)) -> dict:
    """Count, mean, standard deviation (n - 1), extremes and percentiles of the finite
    ``values``; ``n_not_finite`` counts the others (an orbit not captured has no trim)."""
    x = np.asarray(values, dtype=float)
    ok = x[np.isfinite(x)]
    out = {"n": int(ok.size), "n_not_finite": int(x.size - ok.size)}
    if ok.size == 0:
        return out
    out.update(mean=float(ok.mean()), std=float(ok.std(ddof=1)) if ok.size > 1 else 0.0,
               min=float(ok.min()), max=float(ok.max()),
               percentiles={f"{p:g}": float(np.percentile(ok, p)) for p in percentiles})
    return out


def histogram(values, bins: int = 20) -> dict:
    """Counts of the finite ``values`` in ``bins`` equal bins between their extremes."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"edges": [], "counts": []}
    lo, hi = float(x.min()), float(x.max())
    if hi == lo:
        lo, hi = lo - 0.5 * max(abs(lo), 1.0) * 1e-9, hi + 0.5 * max(abs(hi), 1.0) * 1e-9
    counts, edges = np.histogram(x, bins=bins, range=(lo, hi))
    return {"edges": [float(e) for e in edges], "counts": [int(c) for c in counts]}


def probability(flags, level: float = 95.0) -> dict:
    """The fraction of true ``flags`` and its Wilson score interval at ``level`` %."""
    f = np.asarray(flags, dtype=bool)
    n, k = int(f.size), int(f.sum())
    if n == 0:
        return {"p": None, "successes": 0, "n": 0, "interval": None, "level": level}
    z = dp.prx(level)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return {"p": p, "successes": k, "n": n, "interval": [max(0.0, centre - half), min(1.0, centre + half)],
            "level": level}


def text_histogram(title: str, hist: dict, scale: float = 1.0, unit: str = "", width: int = 40) -> list[str]:
    """A histogram as lines of text: the bin's range (values / ``scale``), its count, a bar."""
    counts = hist.get("counts") or []
    if not counts:
        return [f"{title}: no finite values"]
    top = max(counts) or 1
    edges = [e / scale for e in hist["edges"]]
    lines = [f"{title}{f' [{unit}]' if unit else ''}"]
    for k, c in enumerate(counts):
        lines.append(f"  {edges[k]:>11.5g} .. {edges[k + 1]:<11.5g} {c:6d} {'#' * round(width * c / top)}")
    return lines


# --- the results contract -----------------------------------------------------------------------
@dataclass
class MonteCarloResult(Result):
    """A Monte Carlo study's results: ``--csv`` writes the table of samples (SI), the
    printed summary adds ``lines`` (statistics and histograms)."""

    samples: list = field(default_factory=list)
    columns: list = field(default_factory=list)
    lines: list = field(default_factory=list)
    histograms: list = field(default_factory=list)  # (name, title, histogram, scale, unit)

    def csv_text(self) -> str:
        return samples_csv(self.samples, self.columns)

    def report_lines(self) -> list[str]:
        return list(self.lines)

    def histogram_figures(self) -> list:
        """The histograms as step plots, for :attr:`Result.figures` (``workbench run --plots
        DIR`` and ``workbench plot`` of the results JSON)."""
        from .plots import PlotSpec, Series

        out = []
        for name, title, hist, scale, unit in self.histograms:
            if not hist["counts"]:
                continue
            x = np.asarray(hist["edges"]) / scale
            y = np.r_[hist["counts"], hist["counts"][-1]]
            out.append(PlotSpec(f"histogram-{name}", f"Monte Carlo: {title}", f"{title} [{unit}]" if unit else title,
                                "samples", [Series(f"{sum(hist['counts'])} samples", x, y, "step")]))
        return out


def csv_row(record: dict, columns: list) -> list:
    return ["" if record.get(c) is None else record.get(c) for c in columns]


def samples_csv(records: list, columns: list) -> str:
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(columns)
    for r in records:
        w.writerow(csv_row(r, columns))
    return buf.getvalue()


class SampleStream:
    """The CSV of samples written as they come back (header first, flushed after every
    chunk, so an interrupted or killed run keeps what it simulated)."""

    def __init__(self, path, columns: list):
        self.columns = columns
        self.file = open(path, "w", newline="")
        self.writer = csv.writer(self.file)
        self.writer.writerow(columns)
        self.file.flush()
        self.t0 = time.perf_counter()

    def write(self, records: list) -> None:
        for r in records:
            self.writer.writerow(csv_row(r, self.columns))
        self.file.flush()

    def close(self) -> None:
        self.file.close()
