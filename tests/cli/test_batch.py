"""Batch mode: several cases, folders and globs; a failed case does not stop the batch; one
JSON per case and JSON lines; --jobs N and a Dask cluster give the same results."""

import json
import os
import shutil
import signal
import types
from pathlib import Path

import pytest

from workbench import batch, cli

ROOT = Path(__file__).resolve().parents[2]
NBODY = ROOT / "cases" / "nbody"
BROKEN = "schema: 1\nvehicle:\n  stages:\n    - duration: -5 s\n"


@pytest.fixture
def folder(tmp_path):
    cases = tmp_path / "cases"
    cases.mkdir()
    for name in ("example1_jupiter_rendezvous_start.yaml", "example4_nuclear_shuttle.yaml"):
        shutil.copy(NBODY / name, cases / name)
    (cases / "broken.yaml").write_text(BROKEN)
    return cases


def _results(folder: Path) -> dict:
    """The results contracts by file name, without the wall-clock figures."""
    out = {}
    for p in sorted(folder.glob("*.json")):
        data = json.loads(p.read_text())
        data["timing"].pop("wall_s")
        out[p.name] = data
    return out


def test_a_broken_case_fails_the_batch_and_the_others_are_written(folder, tmp_path, capsys):
    out_dir, lines = tmp_path / "out", tmp_path / "all.jsonl"
    assert cli.main(["run", str(folder), "--out-dir", str(out_dir), "--jsonl", str(lines)]) == 1
    captured = capsys.readouterr()
    results = _results(out_dir)
    assert sorted(results) == ["example1_jupiter_rendezvous_start.json", "example4_nuclear_shuttle.json"]
    # Example 1's start problem: payload ratio 0.6285279 (TN D-7543 l. 1748); Example 4:
    # 0.03334 printed (l. 2888), 0.033366 with the case's EREF (README)
    assert results["example1_jupiter_rendezvous_start.json"]["payload_ratio"] == pytest.approx(0.6285279, abs=5e-5)
    assert results["example4_nuclear_shuttle.json"]["payload_ratio"] == pytest.approx(0.03334, abs=1e-4)
    assert all(r["status"] == "converged" for r in results.values())
    message = f"{folder / 'broken.yaml'}:4: vehicle.stages[1].duration: expected a value > 0 s, got '-5 s'"
    assert message in captured.err
    # one summary table: a row per case, the broken one with its message
    table = captured.out.split("batch summary\n")[1].splitlines()
    assert table[0].split()[:3] == ["case", "status", "runs"]
    rows = {row.split()[0]: row for row in table[2:5]}
    assert "invalid" in rows[str(folder / "broken.yaml")] and message in rows[str(folder / "broken.yaml")]
    assert "converged" in rows[str(folder / "example4_nuclear_shuttle.yaml")]
    assert "2 of 3 cases converged or completed" in captured.out
    # JSON lines: every case, the broken one as status invalid
    records = [json.loads(x) for x in lines.read_text().splitlines()]
    assert sorted(r["status"] for r in records) == ["converged", "converged", "invalid"]
    assert next(r for r in records if r["status"] == "invalid")["message"] == message


def test_no_live_redraws_when_stdout_is_not_a_terminal(folder, tmp_path, capsys):
    cli.main(["run", str(folder / "*.yaml"), "--out-dir", str(tmp_path / "o")])
    text = capsys.readouterr().out
    assert "\r" not in text and "\x1b[" not in text
    assert text.count("[1/2]") == 1 and text.count("[2/2]") == 1  # one line per finished case


def test_jobs_give_the_same_results_as_one_process(folder, tmp_path, capsys):
    cli.main(["run", str(folder), "--out-dir", str(tmp_path / "one")])
    assert cli.main(["run", str(folder), "--jobs", "2", "--out-dir", str(tmp_path / "two")]) == 1
    one, two = _results(tmp_path / "one"), _results(tmp_path / "two")
    assert one == two and len(one) == 2


def test_globs_missing_files_and_repeats(folder, tmp_path, capsys):
    start = folder / "example1_jupiter_rendezvous_start.yaml"
    code = cli.main(["run", str(start), str(folder / "example1_*.yaml"), str(tmp_path / "nothere.yaml"),
                     "--out-dir", str(tmp_path / "o")])
    captured = capsys.readouterr()
    assert code == 1  # the missing file counts as a failed case
    assert f"{tmp_path / 'nothere.yaml'}: no such file or folder" in captured.err
    assert captured.out.count("[1/1]") == 1  # the case named twice runs once
    assert "1 of 2 cases converged or completed" in captured.out


def test_all_converged_is_exit_0_and_json_is_for_one_case(folder, tmp_path, capsys):
    (folder / "broken.yaml").unlink()
    assert cli.main(["run", str(folder), "--out-dir", str(tmp_path / "o")]) == 0
    assert cli.main(["run", str(folder), "--json", str(tmp_path / "x.json")]) == 2
    assert "--json and --csv are for one case" in capsys.readouterr().err
    assert cli.main(["run", str(folder), "--jobs", "0"]) == 2
    assert "--jobs: expected a whole number >= 1, got 0" in capsys.readouterr().err


def test_a_stop_request_keeps_what_finished(folder, tmp_path):
    (folder / "broken.yaml").unlink()
    stop = types.SimpleNamespace(flag=False)
    printed = []

    class Out:  # the first finished case asks the batch to stop (as Ctrl-C would)
        width = 80

        def print(self, text="", **kw):
            printed.append(str(text))
            if str(text).startswith("[1/2]"):
                stop.flag = True

    code = batch.run_batch([str(folder)], out_dir=str(tmp_path / "o"), load=cli._load, out=Out(), err=Out(),
                           stop=stop)
    assert code == 130
    assert [p.name for p in (tmp_path / "o").glob("*.json")] == ["example1_jupiter_rendezvous_start.json"]
    assert any("not-run" in line and "example4" in line for line in printed)


def test_cases_run_on_a_dask_cluster(folder, tmp_path, capsys, dask_cluster):
    cli.main(["run", str(folder), "--out-dir", str(tmp_path / "here")])
    assert cli.main(["run", str(folder), "--scheduler", dask_cluster, "--out-dir", str(tmp_path / "dask")]) == 1
    assert _results(tmp_path / "dask") == _results(tmp_path / "here")


def test_output_names_do_not_collide():
    entries = [batch.Entry("a/x.yaml", case=object()), batch.Entry("b/x.yaml", case=object()),
               batch.Entry("d.nml #1", case=object()), batch.Entry("d.nml #2", case=object()),
               batch.Entry("bad.yaml", status="invalid")]
    assert batch.output_names(entries) == {0: "x.json", 1: "b-x.json", 2: "d.json", 3: "d-2.json"}


def test_one_grid_case_on_a_dask_cluster(tmp_path, capsys, dask_cluster, example1_grid_text):
    case = tmp_path / "grid.yaml"
    case.write_text(example1_grid_text(2))
    assert cli.main(["run", str(case), "--quiet", "--json", str(tmp_path / "pool.json")]) == 0
    assert cli.main(["run", str(case), "--quiet", "--scheduler", dask_cluster,
                     "--json", str(tmp_path / "dask.json")]) == 0
    pool, dask = (json.loads((tmp_path / f"{k}.json").read_text()) for k in ("pool", "dask"))
    assert dask["points"] == pool["points"] and len(pool["points"]) == 16
    # a case that is not a grid runs here, and says so
    start = NBODY / "example1_jupiter_rendezvous_start.yaml"
    assert cli.main(["run", str(start), "--quiet", "--scheduler", dask_cluster]) == 0
    assert "is one level1 run, not a grid; it runs in this process" in capsys.readouterr().err
    assert cli.main(["run", str(start), "--quiet", "--scheduler", "my-laptop"]) == 2


REAL_JOB = batch.run_case_job


def dies_once(case, should_stop=None):
    """The batch's job, but the worker running Example 4 is killed (as the out-of-memory
    killer would) the first time; the forked workers find it here by name."""
    marker = Path(os.environ["WB_TEST_MARKER"])
    if "nuclear" in case.name.lower() and not marker.exists():
        marker.write_text("")
        os.kill(os.getpid(), signal.SIGKILL)
    return REAL_JOB(case, should_stop)


def always_dies(case, should_stop=None):
    if "nuclear" in case.name.lower():
        os.kill(os.getpid(), signal.SIGKILL)
    return REAL_JOB(case, should_stop)


def test_a_dead_worker_is_reported_and_its_cases_run_again(folder, tmp_path, capsys, monkeypatch):
    (folder / "broken.yaml").unlink()
    monkeypatch.setenv("WB_TEST_MARKER", str(tmp_path / "killed"))
    monkeypatch.setattr(batch, "run_case_job", dies_once)
    code = cli.main(["run", str(folder), "--jobs", "2", "--out-dir", str(tmp_path / "o")])
    out = capsys.readouterr().out
    assert (tmp_path / "killed").exists() and "note: a worker process died; the pool was started again and runs" in out
    assert code == 0 and len(_results(tmp_path / "o")) == 2  # every case solved, none lost


def test_a_case_whose_worker_always_dies_is_failed(folder, tmp_path, capsys, monkeypatch):
    (folder / "broken.yaml").unlink()
    monkeypatch.setattr(batch, "run_case_job", always_dies)
    assert cli.main(["run", str(folder), "--jobs", "2", "--out-dir", str(tmp_path / "o")]) == 1
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith(str(folder / "example4_nuclear_shuttle.yaml"))
               and "failed" in line)
    assert f"a worker process died while this case ran or waited ({batch.TRIES} times)" in row
