"""Shared fixtures: the bundled cases and a helper to build cases from text."""

import pytest
from paths import CASES


@pytest.fixture(scope="session")
def example1_path():
    return CASES / "nbody" / "example1_jupiter_rendezvous_start.yaml"


@pytest.fixture(scope="session")
def example1(example1_path):
    from workbench.case import load_case

    return load_case(example1_path)


# Example 1's start problem over a 4 x 4 grid of Isp and target travel angle (the grid tests)
GRID = """
sweep:
  scheme: grid
  grid:
    stage[1].isp: [4500 s, 5000 s, 5500 s, 6000 s]
    target.theta: [136 deg, 137 deg, 138 deg, 139 deg]
  workers: {workers}
"""


@pytest.fixture(scope="session")
def example1_grid_text(example1_path):
    """Case text of Example 1's start problem swept over a 4 x 4 grid by ``workers`` workers."""
    def text(workers: int) -> str:
        return example1_path.read_text().split("\noutput:")[0] + GRID.format(workers=workers)
    return text


@pytest.fixture(scope="module")
def dask_cluster():
    """A local Dask cluster of 2 worker processes (one thread each) for the tests of a module
    that run grids, studies and batch cases on a cluster; yields its scheduler address. Closed
    with the module: other tests count the processes this one has as children."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        yield cluster.scheduler_address
