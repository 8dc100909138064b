"""Grids: every combination of axis values, warm-started from converged neighbours, in a
process pool; the results do not depend on the number of workers."""

import dataclasses

import numpy as np
import pytest

from workbench.case import loads_case
from workbench.runners import SweepPoint, run
from workbench.runners.grid import grid_plan

@pytest.fixture(scope="module")
def grid_case(example1_grid_text):
    return loads_case(example1_grid_text(1), "grid.yaml")


def _with_workers(case, n):
    return dataclasses.replace(case, sweep=dataclasses.replace(case.sweep, workers=n))


@pytest.fixture(scope="module")
def one(grid_case):
    events = []
    result = run(_with_workers(grid_case, 1), observer=events.append)
    result.events = events
    return result


def test_two_workers_give_the_same_results_as_one(grid_case, one):
    two = run(_with_workers(grid_case, 2))
    assert two.status == one.status == "converged"
    assert [p.to_json() for p in two.points] == [p.to_json() for p in one.points]
    assert [r.to_json() for r in two.records] == [r.to_json() for r in one.records]
    assert two.trajectories == one.trajectories


def test_every_point_converges_and_reports_progress(one):
    assert len(one.points) == 16 and all(p.converged for p in one.points)
    progress = [e.progress for e in one.events if isinstance(e, SweepPoint)]
    assert progress == [(k, 16) for k in range(1, 17)]
    # grid order (row-major), grid indices and parameter values
    assert [p.index for p in one.points] == list(range(16))
    assert one.points[5].grid_index == (1, 1)
    assert one.points[5].parameters["stage[1].isp"] == 5000.0
    assert one.points[5].parameters["target.theta"] == pytest.approx(np.radians(137.0))
    # the case's own point (Isp 5000 s, 138 deg) is Example 1's start problem (L1748)
    assert one.points[6].payload_ratio == pytest.approx(0.6285279, abs=5e-5)
    # one-line records of all points, numbered through
    assert [r.run for r in one.records] == list(range(1, one.runs + 1))
    assert sum(p.runs for p in one.points) == one.runs
    data = one.to_json()
    assert data["sweep"]["scheme"] == "grid" and data["sweep"]["shape"] == [4, 4]


def test_neighbours_warm_start(one):
    # a point next to the root starts from the root's solution, not the case's guess
    root, child = one.points[6], one.points[7]  # (1, 2) -> (1, 3): theta 138 -> 139 deg
    k = sum(p.runs for p in one.points[:7])
    first = one.records[k]
    assert [first.x[n] for n in root.solution] == pytest.approx(list(root.solution.values()), rel=1e-12)
    assert child.start_error < 0.05


def test_grid_plan_tree():
    order, parent = grid_plan((3, 4), (1, 2))
    assert order[0] == (1, 2) and parent[(1, 2)] is None
    assert parent[(0, 0)] == (1, 0) and parent[(1, 0)] == (1, 1) and parent[(2, 3)] == (1, 3)
    position = {idx: i for i, idx in enumerate(order)}
    assert all(position[parent[i]] < position[i] for i in order if parent[i] is not None)


def test_csv_table(one, tmp_path):
    one.write_csv(tmp_path / "grid.csv")
    lines = (tmp_path / "grid.csv").read_text().splitlines()
    assert len(lines) == 17
    header = lines[0].split(",")
    assert "stage[1].isp [s]" in header and "target.theta [deg]" in header and "grid_index" in header


def test_spawned_workers_get_the_case_by_pickle(grid_case, one, monkeypatch):
    # the start method of macOS and Windows: the case travels to the workers pickled
    import pickle

    from workbench.runners import grid

    assert pickle.loads(pickle.dumps(grid_case)) == grid_case
    monkeypatch.setattr(grid, "START_METHOD", "spawn")
    small = dataclasses.replace(grid_case, sweep=dataclasses.replace(
        grid_case.sweep, values=(grid_case.sweep.values[0][1:3], grid_case.sweep.values[1][2:]), workers=2))
    result = run(small)
    assert result.status == "converged" and len(result.points) == 4
    # (5000, 5500 s) x (138, 139 deg): the same solutions as in the 4 x 4 grid, to the
    # level-1 tolerance (the warm starts differ: the smaller grid is another tree)
    expected = {p.grid_index: p.payload_ratio for p in one.points}
    for p in result.points:
        i, j = p.grid_index
        assert p.payload_ratio == pytest.approx(expected[(i + 1, j + 2)], rel=1e-4)
