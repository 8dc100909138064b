"""Worker processes of the studies (grids, multi-start): Ctrl-C is the parent's, SIGTERM and
SIGHUP end a worker, and a worker never outlives its parent.

:func:`become_worker` is idempotent and holds no state, so a study's task can call it first
thing on whatever executor runs it (a local process pool, a Dask worker): nothing depends
on a pool initializer.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time

_DONE: set[int] = set()  # processes already set up (the pid: a forked child sets itself up again)


def become_worker(parent: int) -> None:
    """Set up this process as a worker of ``parent`` (nothing when it is the parent itself)."""
    pid = os.getpid()
    if pid == parent or pid in _DONE:
        return
    if os.getppid() != parent:  # not a child of the study's process (a Dask worker): its
        return  # nanny and scheduler look after it, and it must outlive this study
    _DONE.add(pid)
    if threading.current_thread() is threading.main_thread():  # signals can be set there only
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops the study
        # a forked worker inherits the parent's handlers (the CLI's stop request): a SIGTERM or
        # SIGHUP sent to a worker must end it, as it ends any process
        for name in ("SIGTERM", "SIGHUP"):
            if hasattr(signal, name):
                signal.signal(getattr(signal, name), signal.SIG_DFL)
    die_with_parent(parent)


def die_with_parent(parent: int) -> None:
    """Workers never outlive the parent: on Linux the kernel kills a worker whose parent
    dies (prctl PR_SET_PDEATHSIG), whatever killed the parent (SIGKILL included); elsewhere
    a thread watches the parent's pid. A parent already gone ends the worker at once."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            PR_SET_PDEATHSIG = 1
            if ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL)) == 0:
                if os.getppid() != parent:  # the parent died before prctl took effect
                    os._exit(1)
                return
        except (OSError, AttributeError):
            pass

    def watch():
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()
