"""Batch runs: ``workbench run`` with several cases, folders or globs.

Every case is loaded first; one that does not load is reported (``file:line: key:
message``) and the others still run. Cases run one after another in this process, ``--jobs
N`` at a time in a local process pool, or, with ``--scheduler ADDRESS``, as tasks on a Dask
cluster. A case that fails does not stop the batch. Each finished case prints one plain line
(no live redraws, no prompts: a batch is for logs and scripts) and writes its results contract
to ``--out-dir`` (one JSON per case, default ``results/``) and/or one line of ``--jsonl FILE``
(compact JSON, in the order the cases finish; a case that did not load is a line with
``status: invalid``). One summary table closes the batch. The exit status is 0 when every
case converged (or completed), 130 when the batch was interrupted, 1 otherwise.

A worker process of the local pool that dies (killed, out of memory) takes the pool and the
cases in it down: that is reported (``note: a worker process died ...``), the pool is started
again and those cases run again, once; a case lost twice is ``failed`` with the reason. On a
cluster the scheduler re-runs a dead worker's cases; one it gives up on is ``failed``.

A case of a batch that runs in parallel (``--jobs`` > 1, or on a cluster) runs its own grid
points and ``costates: auto`` starts in its one process: the batch's parallelism is across
cases. Ctrl-C (SIGTERM, SIGHUP) stops the batch: the cases not started are not run, the
running ones stop after their current trajectory and write what they solved; a second one
aborts at once.
"""

from __future__ import annotations

import glob
import json
import os
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from .errors import WorkbenchError
from .outfiles import write_atomic

CASE_SUFFIXES = (".yaml", ".yml", ".nml", ".deck", ".nbody")


def expand(specs: list[str]) -> tuple[list[Path], list[tuple[str, str]]]:
    """The case files named by ``specs`` (files, folders searched recursively for case files
    and decks, glob patterns), each once, in the order given (a folder's or a pattern's in
    sorted order); and (spec, reason) for each spec that names none."""
    files: list[Path] = []
    missing = []
    seen = set()

    def add(p: Path):
        key = p.resolve()
        if key not in seen:
            seen.add(key)
            files.append(p)

    for spec in specs:
        p = Path(spec)
        if p.is_dir():
            found = sorted(q for q in p.rglob("*") if q.is_file() and q.suffix in CASE_SUFFIXES)
            if not found:
                missing.append((spec, f"no case files ({', '.join(CASE_SUFFIXES)}) in this folder"))
            for q in found:
                add(q)
        elif p.exists():
            add(p)
        elif glob.has_magic(spec):
            found = sorted(Path(q) for q in glob.glob(spec, recursive=True) if Path(q).is_file())
            if not found:
                missing.append((spec, "the pattern matches no file"))
            for q in found:
                add(q)
        else:
            missing.append((spec, "no such file or folder"))
    return files, missing


def is_batch(specs: list[str], jobs: int) -> bool:
    """A batch: more than one spec, a folder, a pattern, or ``--jobs`` > 1."""
    return len(specs) > 1 or jobs > 1 or any(Path(s).is_dir() or (glob.has_magic(s) and not Path(s).exists())
                                             for s in specs)


@dataclass
class Entry:
    """One case of the batch and what became of it."""

    label: str  # the file (and the case's number in a stacked deck)
    name: str = ""
    case: object = None  # None: it did not load
    status: str = "pending"
    message: str = ""
    runs: int = 0
    trajectories: int = 0
    wall_s: float = 0.0
    payload_ratio: float | None = None
    output: str = ""
    json_text: str = ""
    extra: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status in ("converged", "completed")


def load_entries(files: list[Path], missing: list[tuple[str, str]], load) -> list[Entry]:
    """An entry per case (a stacked deck gives several), per file that does not load and per
    spec that names no file; ``load(path)`` is the CLI's loader (cases and decks)."""
    entries = [Entry(spec, status="invalid", message=f"{spec}: {reason}") for spec, reason in missing]
    for path in files:
        try:
            cases = load(path)
        except WorkbenchError as exc:
            entries.append(Entry(str(path), status="invalid", message=str(exc)))
            continue
        for k, case in enumerate(cases, 1):
            label = str(path) if len(cases) == 1 else f"{path} #{k}"
            entries.append(Entry(label, name=case.name, case=case))
    return entries


def output_names(entries: list[Entry]) -> dict[int, str]:
    """A JSON file name per runnable entry: the file's stem, ``stem-k`` for the k-th case of
    a deck, the parent folder's name before it where two would collide."""
    names: dict[int, str] = {}
    taken: set[str] = set()
    for i, e in enumerate(entries):
        if e.case is None:
            continue
        path = Path(e.label.split(" #")[0])
        k = e.label.split(" #")[1] if " #" in e.label else ""
        base = path.stem + (f"-{k}" if k and k != "1" else "")
        name = base
        if name in taken:
            name = f"{path.parent.name}-{base}" if path.parent.name else base
        n = 2
        while name in taken:
            name, n = f"{base}-{n}", n + 1
        taken.add(name)
        names[i] = name + ".json"
    return names


def _serial(case):
    """A case as it runs inside one process of a parallel batch: its grid points and
    ``costates: auto`` starts in that process (the batch's parallelism is across cases)."""
    if case.sweep is not None:
        case = replace(case, sweep=replace(case.sweep, workers=1, executor="processes"))
    if case.level1 is not None and getattr(case.level1, "start", None) is not None:
        case = replace(case, level1=replace(case.level1, start=replace(case.level1.start, workers=1)))
    return case


def on_scheduler(case, address: str, err=None):
    """One case run from this process with ``--scheduler``: a grid's points on the cluster
    (another case has nothing to spread; ``err`` is told that it runs here)."""
    from .executors import is_address

    if not is_address(address):
        raise WorkbenchError(f"--scheduler: expected a Dask scheduler address such as tcp://127.0.0.1:8786, "
                             f"got {address!r}")
    if case.sweep is not None and case.sweep.scheme == "grid":
        return replace(case, sweep=replace(case.sweep, executor=address))
    if "montecarlo" in case.sections:  # a Monte Carlo study's samples
        return replace(case, sections={**case.sections,
                                       "montecarlo": dict(case.sections["montecarlo"], executor=address)})
    if err is not None:
        err.print(f"note: --scheduler: {case.file or case.name} is one {case.mode} run, not a grid; it runs in "
                  "this process (a batch of several cases runs each case on the cluster)", markup=False)
    return case


# a worker process of the local batch pool: the parent's stop request (a shared event)
_STOP = None


def _init_worker(parent: int, stop) -> None:
    from .runners.workers import become_worker

    global _STOP
    become_worker(parent)
    _STOP = stop


def run_case_job(case, should_stop=None) -> dict:
    """Run one case (in this process, a pool worker or a Dask worker) and return what the
    batch keeps: the results contract as JSON text and the summary figures."""
    from .runners import run

    if should_stop is None and _STOP is not None:
        should_stop = _STOP.is_set
    t0 = time.perf_counter()
    try:
        result = run(case, observer=None, should_stop=should_stop)
    except WorkbenchError as exc:
        return {"status": "invalid", "message": str(exc), "wall_s": time.perf_counter() - t0}
    if should_stop is not None and should_stop() and result.status not in ("converged", "completed"):
        result.status = "cancelled"
    pr = result.headline().get("payload_ratio")
    return {"status": result.status, "message": result.message, "runs": result.runs,
            "trajectories": result.trajectories, "wall_s": result.wall_s,
            "payload_ratio": pr if pr is not None and pr == pr else None, "json_text": result.json_text()}


def run_batch(specs, *, jobs: int = 1, scheduler: str | None = None, out_dir: str | None = "results",
              jsonl: str | None = None, load, out, err, stop=None) -> int:
    """Run the batch (see the module text); ``out``/``err`` are rich consoles, ``stop`` the
    CLI's stop request (its ``flag``). Returns the exit status."""
    files, missing = expand(list(specs))
    entries = load_entries(files, missing, load)
    names = output_names(entries)
    for e in entries:
        if e.case is None:
            err.print(f"error: {e.message}", markup=False)
    folder = Path(out_dir) if out_dir else None
    try:
        if folder is not None:
            folder.mkdir(parents=True, exist_ok=True)
            if not os.access(folder, os.W_OK):
                raise OSError(f"{folder} is not writable")
        lines = open(jsonl, "w", encoding="utf-8") if jsonl else None  # noqa: SIM115 - closed below
    except OSError as exc:
        err.print(f"error: cannot write the batch's results ({exc})", markup=False)
        return 2
    runnable = [i for i, e in enumerate(entries) if e.case is not None]
    done = 0
    t0 = time.perf_counter()

    def keep(i: int, got: dict):
        nonlocal done
        e = entries[i]
        done += 1
        e.status, e.message = got["status"], got.get("message", "")
        e.runs, e.trajectories, e.wall_s = got.get("runs", 0), got.get("trajectories", 0), got.get("wall_s", 0.0)
        e.payload_ratio, e.json_text = got.get("payload_ratio"), got.get("json_text", "")
        if e.json_text and folder is not None:
            target = folder / names[i]
            try:
                write_atomic(target, e.json_text)
                e.output = str(target)
            except OSError as exc:
                e.output = f"not written ({exc.strerror or exc})"
        if lines is not None:
            data = json.loads(e.json_text) if e.json_text else _invalid(e)
            lines.write(json.dumps(data, allow_nan=False, separators=(",", ":")) + "\n")
            lines.flush()
        out.print(f"[{done}/{len(runnable)}] {e.label}: {e.status} ({_brief(e)})", markup=False)

    if lines is not None:
        for e in entries:
            if e.case is None:
                lines.write(json.dumps(_invalid(e)) + "\n")
        lines.flush()
    stopped = False
    try:
        if scheduler or jobs > 1:
            stopped = _on_executor(entries, runnable, keep, stop, jobs=jobs, scheduler=scheduler,
                                   note=lambda text: out.print(f"note: {text}", markup=False))
        else:
            for i in runnable:
                if stop is not None and stop.flag:
                    stopped = True
                    break
                keep(i, run_case_job(entries[i].case, (lambda: stop.flag) if stop is not None else None))
            stopped = stopped or (stop is not None and stop.flag)
    finally:
        if lines is not None:
            lines.close()
    for i in runnable:
        if entries[i].status == "pending":
            entries[i].status, entries[i].message = "not-run", "the batch was stopped before this case"
    _summary(entries, out, time.perf_counter() - t0, folder, jsonl)
    if stopped:
        return 130
    return 0 if all(e.ok for e in entries) else 1


class _LocalPool:
    """The batch's local process pool, started again when a worker dies (a dead worker breaks
    a ``ProcessPoolExecutor`` and every case in it)."""

    def __init__(self, jobs: int):
        import multiprocessing

        from .runners.grid import START_METHOD

        self.jobs, self.ctx = jobs, multiprocessing.get_context(START_METHOD)
        self.event = self.ctx.Event()  # the stop request, seen by every worker
        self.executor = self._start()

    def _start(self):
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(max_workers=self.jobs, mp_context=self.ctx, initializer=_init_worker,
                                   initargs=(os.getpid(), self.event))

    def restart(self):
        self.executor.shutdown(wait=True, cancel_futures=True)
        self.executor = self._start()

    def kill(self):
        for proc in list(dict(getattr(self.executor, "_processes", None) or {}).values()):
            if proc.is_alive():
                proc.kill()

    def close(self):
        self.executor.shutdown(wait=True, cancel_futures=True)


TRIES = 2  # runs of a case whose worker process died before it is marked failed


def _on_executor(entries, runnable, keep, stop, jobs: int = 0, scheduler: str | None = None, note=None) -> bool:
    """Run the cases on the local pool of ``jobs`` processes or on the Dask cluster at
    ``scheduler``; True if the batch was stopped. A local worker that dies takes the pool and
    its cases with it: the pool is started again and those cases run again (once); on a
    cluster the scheduler re-runs a dead worker's cases itself."""
    # here, not at import: `workbench run` of one case reads only is_batch from this module
    from concurrent.futures import FIRST_COMPLETED, wait
    from concurrent.futures.process import BrokenProcessPool

    from .runners.faults import fault_text

    pool = None
    if scheduler:
        from .executors import dask_executor

        executor, close = dask_executor(scheduler)
    else:
        pool = _LocalPool(min(jobs, max(1, len(runnable))))
        close = pool.close
    futures, tries = {}, dict.fromkeys(runnable, 0)
    stopped = False

    def submit(i):
        tries[i] += 1
        ex = pool.executor if pool is not None else executor
        futures[ex.submit(run_case_job, _serial(entries[i].case))] = i

    try:
        for i in runnable:
            submit(i)
        while futures:
            finished, _ = wait(list(futures), timeout=0.2, return_when=FIRST_COMPLETED)
            lost = []
            for f in sorted(finished, key=lambda f: futures[f]):
                i = futures.pop(f)
                try:
                    got = f.result()
                except BrokenProcessPool:
                    lost.append(i)
                    continue
                except Exception as exc:  # noqa: BLE001 - this case failed; the batch goes on
                    got = {"status": "failed", "message": (f"the Dask workers running it died ({exc})"
                                                           if type(exc).__name__ == "KilledWorker" else
                                                           f"the case raised {fault_text(exc)}")}
                keep(i, got)
            if lost and pool is not None:  # every case still in the broken pool is lost with it
                lost += [futures.pop(f) for f in list(futures)]
                pool.restart()
                again = [i for i in sorted(lost) if tries[i] < TRIES and not stopped]
                if note is not None:
                    note("a worker process died; the pool was started again"
                         + (f" and runs {len(again)} case(s) again: {', '.join(entries[i].label for i in again)}"
                            if again else ""))
                for i in sorted(lost):
                    if i in again:
                        submit(i)
                    else:
                        keep(i, {"status": "failed", "message": f"a worker process died while this case ran or "
                                 f"waited ({tries[i]} times); nothing of it was kept"})
            if stop is not None and stop.flag and not stopped:
                stopped = True
                if pool is not None:
                    pool.event.set()  # the running cases stop after their current trajectory
                for f in [f for f in futures if f.cancel()]:
                    futures.pop(f)
    except BaseException:
        if pool is not None:
            pool.kill()
        raise
    finally:
        close()
    return stopped


def _invalid(e: Entry) -> dict:
    return {"status": e.status, "converged": False, "message": e.message,
            "case": {"name": e.name or None, "file": e.label}}


def _brief(e: Entry) -> str:
    parts = []
    if e.runs:
        parts.append(f"{e.runs} runs")
    if e.wall_s:
        parts.append(f"{e.wall_s:.2f} s")
    if e.payload_ratio is not None:
        parts.append(f"payload ratio {e.payload_ratio:.7f}")
    if not e.ok and e.message:
        parts.append(e.message)
    return ", ".join(parts) or e.message


def summary_lines(entries) -> list[str]:
    """The closing table as plain text: one row per case, columns padded to their widest
    cell (a log or a pipe gets the same table as a terminal)."""
    heads = ("case", "status", "runs", "trajectories", "wall s", "payload ratio", "results / message")
    rows = [(e.label, e.status, str(e.runs) if e.case is not None else "",
             str(e.trajectories) if e.case is not None else "", f"{e.wall_s:.2f}" if e.wall_s else "",
             f"{e.payload_ratio:.7f}" if e.payload_ratio is not None else "",
             e.output if e.ok and e.output else (e.message or e.output).replace("\n", " ")) for e in entries]
    widths = [max(len(r[k]) for r in [heads, *rows]) for k in range(len(heads) - 1)]
    right = (False, False, True, True, True, True)

    def line(cells):
        parts = [c.rjust(w) if r else c.ljust(w) for c, w, r in zip(cells, widths, right)]
        return "  ".join(parts + [cells[-1]]).rstrip()

    return [line(heads), "  ".join("-" * w for w in widths) + "  " + "-" * len(heads[-1])] + [line(r) for r in rows]


def _summary(entries, out, wall: float, folder, jsonl) -> None:
    out.print("\nbatch summary", markup=False)
    for text in summary_lines(entries):
        out.print(text, markup=False, highlight=False)
    ok = sum(e.ok for e in entries)
    where = "; ".join(w for w in (f"JSON per case in {folder}" if folder else "",
                                  f"JSON lines in {jsonl}" if jsonl else "") if w)
    out.print(f"{ok} of {len(entries)} cases converged or completed, {wall:.2f} s" + (f"; {where}" if where else ""),
              markup=False)
