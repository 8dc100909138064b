"""Nothing lost at the end of a run: output paths checked before the run, atomic writes
(a kill or a second Ctrl-C during the write leaves the previous file whole), a fallback
file when the write still fails, SIGTERM and SIGHUP handled as Ctrl-C, grid workers that
die or whose parent dies."""

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import workbench.runners
from workbench import cli, outfiles
from workbench.runners import RunRecord, SweepPoint

ROOT = Path(__file__).resolve().parents[2]
START = ROOT / "cases" / "nbody" / "example1_jupiter_rendezvous_start.yaml"
@pytest.fixture
def grid_case(tmp_path, example1_grid_text) -> Path:
    path = tmp_path / "grid.yaml"
    path.write_text(example1_grid_text(2))
    return path


def signal_after(monkeypatch, kind, *signums):
    """Make the CLI's run send ``signums`` to this process at the first ``kind`` event: the
    real handlers, at a known point of the run."""
    real = workbench.runners.run

    def run(case, registry=None, observer=None, should_stop=None):
        sent = []

        def watch(event):
            if observer:
                observer(event)
            if isinstance(event, kind) and not sent:
                sent.append(True)
                for s in signums:
                    os.kill(os.getpid(), s)

        return real(case, registry, watch, should_stop)

    monkeypatch.setattr(workbench.runners, "run", run)


def test_an_output_folder_is_refused_before_the_run(tmp_path, capsys):
    assert cli.main(["run", str(START), "--json", str(tmp_path)]) == 2
    captured = capsys.readouterr()
    assert captured.err.strip().endswith(f"error: --json {tmp_path}: is a folder; give a file name")
    assert "status:" not in captured.out  # nothing was computed


def test_an_unwritable_output_path_is_refused_before_the_run(tmp_path, capsys):
    blocker = tmp_path / "file.txt"
    blocker.write_text("a file, not a folder\n")
    assert cli.main(["run", str(START), "--quiet", "--csv", str(blocker / "points.csv")]) == 2
    captured = capsys.readouterr()
    assert (f"error: --csv {blocker / 'points.csv'}: cannot write a file there ({blocker} is a file, "
            "not a folder)") in captured.err
    assert "status:" not in captured.out


def test_a_failed_final_write_goes_to_a_fallback_file(tmp_path, capsys, monkeypatch):
    target = tmp_path / "r.json"
    real = outfiles.write_atomic

    def disk_full(path, text):
        if Path(path) == target:
            raise OSError(28, "No space left on device")
        real(path, text)

    monkeypatch.setattr(outfiles, "write_atomic", disk_full)
    monkeypatch.setattr(outfiles.tempfile, "gettempdir", lambda: str(tmp_path / "fallback"))
    assert cli.main(["run", str(START), "--quiet", "--json", str(target)]) == cli.EXIT_NOT_WRITTEN
    err = capsys.readouterr().err
    fallback = outfiles.fallback_path(target)
    assert f"error: cannot write {target} (No space left on device); written to {fallback} instead" in err
    assert json.loads(fallback.read_text())["status"] == "converged"
    assert not target.exists()


def test_without_any_writable_place_the_json_goes_to_stdout(tmp_path, capsys, monkeypatch):
    def nowhere(path, text):
        raise OSError(30, "Read-only file system")

    monkeypatch.setattr(outfiles, "write_atomic", nowhere)
    assert cli.main(["run", str(START), "--quiet", "--json", str(tmp_path / "r.json")]) == cli.EXIT_NOT_WRITTEN
    captured = capsys.readouterr()
    assert "nor a fallback file; the JSON follows on standard output" in captured.err
    start = captured.out.index("{\n")
    data = json.loads(captured.out[start:captured.out.index("\n}\n", start) + 2])
    assert data["status"] == "converged"


def test_a_kill_during_the_write_leaves_the_previous_file(tmp_path):
    target = tmp_path / "r.json"
    target.write_text('{"status": "converged", "previous": true}\n')
    # a child writes a new result and is killed with SIGKILL while the data is on its way to
    # the disk (blocked in fsync, after every byte is written to the temporary file)
    script = textwrap.dedent(f"""
        import os, sys, time
        from workbench import outfiles
        def fsync(fd):
            print("writing", flush=True)
            time.sleep(60)
        outfiles.os.fsync = fsync
        outfiles.write_atomic({str(target)!r}, '{{"status": "new"}}' * 100000)
    """)
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        assert child.stdout.readline() == "writing\n"
        child.kill()
    finally:
        child.wait(timeout=60)
    assert json.loads(target.read_text()) == {"status": "converged", "previous": True}


def test_an_interrupt_during_the_write_leaves_no_temporary_file(tmp_path, monkeypatch):
    target = tmp_path / "r.json"
    target.write_text("{}\n")

    def interrupted(fd):
        raise KeyboardInterrupt  # the second Ctrl-C, arriving inside the write

    monkeypatch.setattr(outfiles.os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        outfiles.write_atomic(target, '{"new": 1}\n')
    assert target.read_text() == "{}\n" and sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_and_sighup_stop_the_run_and_write_what_was_solved(tmp_path, capsys, monkeypatch, signum):
    out = tmp_path / "r.json"
    before = signal.getsignal(signum)  # SIG_DFL, or SIG_IGN for SIGHUP under nohup
    signal_after(monkeypatch, RunRecord, signum)
    assert cli.main(["run", str(START), "--quiet", "--json", str(out)]) == 130
    assert f"{signal.Signals(signum).name}: stopping after the current trajectory" in capsys.readouterr().err
    data = json.loads(out.read_text())
    assert data["status"] == "cancelled" and data["runs"] >= 1 and data["solution"]
    assert signal.getsignal(signum) == before  # the handlers are put back


def test_a_second_signal_aborts_at_once_and_leaves_the_old_file(tmp_path, capsys, monkeypatch):
    out = tmp_path / "r.json"
    out.write_text('{"status": "converged", "previous": true}\n')
    signal_after(monkeypatch, RunRecord, signal.SIGINT, signal.SIGINT)
    assert cli.main(["run", str(START), "--quiet", "--json", str(out)]) == 130
    assert "aborted" in capsys.readouterr().err
    assert json.loads(out.read_text())["previous"] is True
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


def test_sigterm_stops_a_grid_and_its_workers(tmp_path, capsys, monkeypatch, grid_case):
    out = tmp_path / "r.json"
    signal_after(monkeypatch, SweepPoint, signal.SIGTERM)
    assert cli.main(["run", str(grid_case), "--quiet", "--json", str(out)]) == 130
    data = json.loads(out.read_text())
    assert data["status"] == "cancelled" and data["points"]
    assert all(p["converged"] for p in data["points"])  # the points being solved were finished
    assert multiprocessing.active_children() == []


def test_a_killed_worker_ends_the_grid_with_the_solved_points(tmp_path, capsys, monkeypatch, example1_grid_text):
    # points slow enough (EREF 1e-10: some 0.1 s each) that the pool is still busy when the
    # first solved point reaches the parent and a worker is killed
    grid_case = tmp_path / "grid.yaml"
    text = example1_grid_text(2)
    assert "    eref: 1.0e-4 " in text
    grid_case.write_text(text.replace("    eref: 1.0e-4 ", "    eref: 1.0e-10 "))
    out = tmp_path / "r.json"
    real = workbench.runners.run
    killed = []

    def run(case, registry=None, observer=None, should_stop=None):
        def kill_a_worker(event):
            if isinstance(event, SweepPoint) and not killed:
                worker = multiprocessing.active_children()[0]
                os.kill(worker.pid, signal.SIGKILL)
                killed.append(worker.pid)

        return real(case, registry, kill_a_worker, should_stop)

    monkeypatch.setattr(workbench.runners, "run", run)
    assert cli.main(["run", str(grid_case), "--quiet", "--json", str(out)]) == 1
    data = json.loads(out.read_text())
    assert data["status"] == "failed"
    assert data["message"].startswith(f"a worker process died (pid {killed[0]}, killed by SIGKILL); the grid "
                                      f"ended there: the {len(data['points'])} points solved are kept")
    assert 1 <= len(data["points"]) < 16 and all(p["converged"] for p in data["points"])
    assert data["sweep"]["solved_points"] == len(data["points"])
    assert multiprocessing.active_children() == []


def _state(pid: int) -> str | None:
    """The process state letter from /proc (None: gone); 'Z' is dead, waiting to be reaped."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_do_not_outlive_a_killed_parent(grid_case):
    script = textwrap.dedent(f"""
        import multiprocessing, time
        from workbench.case import load_case
        from workbench.runners import SweepPoint, run
        def hold(event):
            if isinstance(event, SweepPoint):
                print(" ".join(str(p.pid) for p in multiprocessing.active_children()), flush=True)
                time.sleep(600)  # the parent is killed here, its workers alive
        run(load_case({str(grid_case)!r}), observer=hold)
    """)
    parent = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    try:
        workers = [int(p) for p in parent.stdout.readline().split()]
        assert len(workers) == 2 and all(_state(w) not in (None, "Z") for w in workers)
    finally:
        parent.kill()  # SIGKILL: no handler, no cleanup in the parent
        parent.wait(timeout=60)
    deadline = time.monotonic() + 30.0  # a bound on the wait, not a measured time
    while any(_state(w) not in (None, "Z") for w in workers) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert [_state(w) in (None, "Z") for w in workers] == [True, True]
