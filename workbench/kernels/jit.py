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


def module_from_file(name: str, path):
    """Import the module file ``path`` as ``name`` (in sys.modules; not left there if it fails)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def preload_blas() -> None:
    """Load scipy's ``cython_blas`` and ``cython_lapack`` extension modules by themselves,
    before numba is imported.

    Importing numba imports ``numba.np.arraymath``, which checks that BLAS is there with
    ``import scipy.linalg.cython_blas``; through ``scipy/linalg/__init__.py`` that costs
    the whole of ``scipy.linalg`` (about as much as numba itself, 0.15-0.3 s), of which numba
    then uses only these two modules (their function pointers). A submodule already in
    ``sys.modules`` is imported without its parent package, so numba finds them and
    ``scipy.linalg`` loads only when a solver asks for it (its ``__init__`` then binds the
    same modules). Anything unexpected (another scipy layout, no scipy) leaves the ordinary
    import to numba."""
    import importlib.util
    import os

    if "numba" in sys.modules or "scipy.linalg" in sys.modules:
        return
    try:
        spec = importlib.util.find_spec("scipy")
        folder = os.path.join(spec.submodule_search_locations[0], "linalg")
        for name in ("cython_blas", "cython_lapack"):
            full = f"scipy.linalg.{name}"
            if full in sys.modules:
                continue
            files = [f for f in os.listdir(folder) if f.startswith(name + ".") and f.endswith((".so", ".pyd"))]
            module_from_file(full, os.path.join(folder, files[0]))
    except Exception:  # noqa: BLE001 - only a start-up saving: numba imports scipy.linalg itself
        return


def _real_njit():
    preload_blas()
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
