"""Trajectory workbench: NBODY and MAESTRO re-implemented, with a plugin registry.

The scripting API (:mod:`workbench.api`) is available from the package itself and is
imported on first use, so that ``import workbench`` (and ``workbench --help``) stays cheap::

    import workbench as wb
    result = wb.run(wb.load_case("cases/nbody/example1_jupiter_rendezvous_start.yaml"))
"""

__version__ = "0.1.0"

# names of workbench.api served lazily (module __getattr__, PEP 562)
_API = ("load_case", "run", "fly", "study", "Value", "Matched", "Result", "Point", "Trajectory", "Study")
__all__ = ["__version__", *_API]


def __getattr__(name):
    if name in _API:
        from . import api

        return getattr(api, name)
    raise AttributeError(f"module 'workbench' has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + list(_API))
