"""Study executors: where the independent points of grids, studies, ``costates: auto`` starts
and batch cases run.

Every study submits pure functions of picklable arguments to a
``concurrent.futures.Executor``, so any executor serves: the local process pool (the
default), this process (one worker), or a ``dask.distributed`` cluster. A cluster is named
by its scheduler's address (``tcp://HOST:8786``; ``workbench run --scheduler ADDRESS``, a
grid's ``sweep.executor``), or given as a client's executor (``client.get_executor()``) to
:func:`workbench.api.study`. The workers of a cluster must have the same packages installed
(the workbench and its plugins): a point checks this before it is solved.
"""

from __future__ import annotations

from .errors import WorkbenchError

# the schemes of dask.distributed's comm addresses
SCHEMES = ("tcp://", "tls://", "inproc://", "ucx://", "ws://", "wss://")


def is_address(text) -> bool:
    """Whether ``text`` is a Dask scheduler address (``tcp://127.0.0.1:8786``)."""
    return isinstance(text, str) and text.startswith(SCHEMES)


def dask_client(address: str):
    """A ``distributed.Client`` connected to the scheduler at ``address`` (bad input if the
    package is missing or nothing answers there)."""
    try:
        from distributed import Client
    except ImportError:
        raise WorkbenchError(f"a Dask scheduler ({address}) needs the package distributed: "
                             "pip install 'trajectory-workbench[dask]'") from None
    try:
        return Client(address, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise WorkbenchError(f"cannot reach the Dask scheduler at {address} ({exc})") from None


def dask_executor(address: str):
    """(executor, close) for the cluster at ``address``: its client's executor, and a
    function that closes the client (the cluster stays up)."""
    client = dask_client(address)
    executor = client.get_executor()

    def close():
        try:
            executor.shutdown(wait=False)
        finally:
            client.close()

    return executor, close
