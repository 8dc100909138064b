"""Grids and studies on any executor: the local pool, a given ProcessPoolExecutor, a Dask
cluster named by sweep.executor; the same points everywhere. Workers check that they have
the parent's plugins; a Dask worker that dies has its points re-run, none lost."""

import dataclasses
import os
import signal
from concurrent.futures import ProcessPoolExecutor

import pytest

import workbench as wb
from workbench.case import loads_case
from workbench.runners import SweepPoint, run
from workbench.runners import grid


@pytest.fixture(scope="module")
def grid_case(example1_grid_text):
    return loads_case(example1_grid_text(2), "grid.yaml")


@pytest.fixture(scope="module")
def pool(grid_case):
    return run(grid_case)


def _points(result):
    return [p.to_json() for p in result.points]


def test_a_grid_on_a_dask_cluster_equals_the_local_pool(grid_case, pool, dask_cluster):
    on_dask = dataclasses.replace(grid_case, sweep=dataclasses.replace(grid_case.sweep, executor=dask_cluster))
    result = run(on_dask)
    assert pool.status == result.status == "converged" and len(result.points) == 16
    assert _points(result) == _points(pool)
    assert [r.to_json() for r in result.records] == [r.to_json() for r in pool.records]


def test_sweep_executor_is_validated(example1_grid_text):
    from workbench.errors import CaseError

    text = example1_grid_text(2).replace("  workers: 2", "  workers: 2\n  executor: my-laptop")
    with pytest.raises(CaseError, match=r"sweep\.executor: expected processes \(the local pool\) or a Dask "
                                        r"scheduler address such as tcp://127\.0\.0\.1:8786, got 'my-laptop'"):
        loads_case(text, "grid.yaml")
    case = loads_case(text.replace("my-laptop", "tcp://10.0.0.1:8786"), "grid.yaml")
    assert case.sweep.executor == "tcp://10.0.0.1:8786"


def test_any_executor_and_the_same_points(grid_case, pool):
    from workbench.registry import default_registry

    with ProcessPoolExecutor(max_workers=2) as ex:
        given = grid.run_grid(grid_case, default_registry(), executor=ex)
    assert _points(given) == _points(pool)


def test_a_worker_without_the_plugins_is_reported(grid_case, monkeypatch):
    real = grid.plugin_names
    monkeypatch.setattr(grid, "plugin_names", lambda reg: real(reg) + (("forces", ("no-such-force",)),))
    small = dataclasses.replace(grid_case, sweep=dataclasses.replace(
        grid_case.sweep, values=(grid_case.sweep.values[0][:2], grid_case.sweep.values[1][:1])))
    with ProcessPoolExecutor(max_workers=1) as ex:
        from workbench.registry import default_registry

        result = grid.run_grid(small, default_registry(), executor=ex)
    assert len(result.points) == 2 and all(p.status == "failed" for p in result.points)
    assert "lacks plugins the study uses: forces no-such-force; install the same packages there" in \
        result.points[0].message


def test_points_plan_is_a_minimum_spanning_tree():
    pts = [{"a": 0.0}, {"a": 3.0}, {"a": 1.0}, {"a": 10.0}, {"a": 2.0}]
    order, parent = grid.points_plan(pts, {"a": 0.9}, {"a": 1.0})
    assert order[0] == (2,) and parent[(2,)] is None  # the point nearest the case's own value
    assert parent[(0,)] == (2,) and parent[(4,)] == (2,) and parent[(1,)] == (4,) and parent[(3,)] == (1,)
    position = {idx: i for i, idx in enumerate(order)}
    assert all(position[parent[i]] < position[i] for i in order if parent[i] is not None)


def test_a_study_of_points_solves_each_like_the_case_itself(example1):
    points = [{"stage[1].isp": "5100 s"}, {"stage[1].isp": "5000 s", "target.theta": "137 deg"},
              {"target.theta": "139 deg"}]
    result = wb.study(example1, points=points, executor=1).result()
    assert result.sweep["scheme"] == "points" and [p.index for p in result.points] == [0, 1, 2]
    for p, given in zip(result.points, points):
        alone = wb.run(example1.with_values(given))
        assert p.converged and alone.converged
        # the same level-1 problem from another start: equal to its tolerance (TOLER 1e-4)
        assert p.payload_ratio.to("1") == pytest.approx(alone.payload_ratio.to("1"), abs=2e-5)
        assert p.parameters["stage[1].isp"].to("s") == pytest.approx(
            float(given.get("stage[1].isp", "5000 s").split()[0]))


def test_a_dask_worker_that_dies_has_its_points_re_run(example1_grid_text, tmp_path, dask_cluster):
    from distributed import Client

    # points slow enough (EREF 1e-10) that a worker is busy when it is killed
    text = example1_grid_text(2).replace("    eref: 1.0e-4 ", "    eref: 1.0e-10 ")
    case = loads_case(text, "grid.yaml")
    case = dataclasses.replace(case, sweep=dataclasses.replace(
        case.sweep, values=(case.sweep.values[0][:3], case.sweep.values[1][1:]), executor=dask_cluster))
    with Client(dask_cluster) as client:
        pids = list(client.run(os.getpid).values())
    killed = []

    def kill_one(event):
        if isinstance(event, SweepPoint) and not killed:
            os.kill(pids[0], signal.SIGKILL)  # the nanny starts a new worker; the scheduler re-runs its points
            killed.append(pids[0])

    result = run(case, observer=kill_one)
    assert killed and len(result.points) == 9  # none lost
    assert "1 Dask worker(s) left the cluster during the grid (tcp://" in result.message  # and it is said
    assert all(p.converged or (p.status == "failed" and "Dask workers solving it died" in p.message)
               for p in result.points)
    assert sum(p.converged for p in result.points) >= 8
