"""The workbench's built-in plugins, registered through entry points like any other."""

from pathlib import Path

from workbench.kernels import _HERE as _KERNELS, stamp_cache

# the built-in kernels call each other and workbench.kernels across files (numba checks
# only a function's own file): clear their cache when any of those sources changes
stamp_cache(Path(__file__).resolve().parent, depends=(_KERNELS,))
