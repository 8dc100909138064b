"""numba's ``njit``, deferred: the kernels of a module are compiled (or loaded from
numba's disk cache) only when the first flight needs them, so the commands that fly
nothing (``--help``, ``validate``, ``plugins``, ``quantities``, opening the TUI) never
import numba.

``njit(...)`` returns a :class:`Deferred` that records the Python function and the
options. The first call of any deferred kernel, the first attribute a caller asks of one
(``py_func`` excepted), or :func:`materialize` (which the engine calls before it builds a
flight) imports numba and turns every recorded function into its dispatcher, with the
same options as an eager ``njit`` (so the same cache files), and then rebinds every
module global and closure cell that still holds a :class:`Deferred` to its dispatcher:
compiled code that calls another kernel resolves the name at its own compile time, which
comes after this, so it sees the dispatcher exactly as before. After that, ``njit`` is
numba's own.
"""

from __future__ import annotations

import functools
import sys
import threading

_pending: list["Deferred"] = []
_live = False
_lock = threading.RLock()


class Deferred:
    """A kernel whose numba dispatcher is made on first use (see the module text)."""

    def __init__(self, fn, args, options):
        functools.update_wrapper(self, fn)
        self.py_func = fn
        self._args, self._options = args, options
        self._dispatcher = None

    def dispatcher(self):
        if self._dispatcher is None:
            materialize()
        return self._dispatcher

    def __call__(self, *args, **kw):
        return self.dispatcher()(*args, **kw)

    def __getattr__(self, name):
        if name.startswith("__") or name in ("_dispatcher", "_args", "_options", "py_func"):
            raise AttributeError(name)
        return getattr(self.dispatcher(), name)

    def __repr__(self):
        return f"<deferred kernel {self.__module__}.{self.__qualname__}>"


def _real_njit():
    from numba import njit

    return njit


def njit(*args, **options):
    """``numba.njit``, deferred until :func:`materialize` (same call forms)."""
    if _live:
        return _real_njit()(*args, **options)
    if len(args) == 1 and callable(args[0]) and not options and not isinstance(args[0], (str, list, tuple)) \
            and getattr(args[0], "__code__", None) is not None:
        return _record(args[0], (), {})

    def wrap(fn):
        if _live:
            return _real_njit()(*args, **options)(fn)
        return _record(fn, args, options)
    return wrap


def _record(fn, args, options) -> Deferred:
    with _lock:
        d = Deferred(fn, args, options)
        _pending.append(d)
        return d


def materialize() -> None:
    """Import numba and make the dispatchers of every deferred kernel (idempotent)."""
    global _live
    with _lock:
        if _live and not _pending:
            return
        real = _real_njit()
        _live = True
        todo = list(_pending)
        _pending.clear()
        for d in todo:
            d._dispatcher = real(*d._args, **d._options)(d.py_func)
        _rebind(todo)


def _swap(namespace: dict) -> None:
    for name, value in list(namespace.items()):
        if type(value) is Deferred and value._dispatcher is not None:
            namespace[name] = value._dispatcher


def _swap_cells(fn) -> None:
    for cell in getattr(fn, "__closure__", None) or ():
        try:
            content = cell.cell_contents
        except ValueError:
            continue
        if type(content) is Deferred and content._dispatcher is not None:
            cell.cell_contents = content._dispatcher


def _rebind(done) -> None:
    """Every module global and closure cell holding a Deferred: its dispatcher."""
    for d in done:  # the kernels' own modules (even one not in sys.modules) and closures
        _swap(d.py_func.__globals__)
        _swap_cells(d.py_func)
    for module in list(sys.modules.values()):
        namespace = getattr(module, "__dict__", None)
        if isinstance(namespace, dict):
            _swap(namespace)


def resolve(fn):
    """The dispatcher of a deferred kernel (anything else as it is)."""
    return fn.dispatcher() if type(fn) is Deferred else fn
