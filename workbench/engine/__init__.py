"""The engine: building compiled flights from a case and flying them."""

from ..kernels.jit import preload_blas

# before the engine's kernel modules import numba (a saving of start-up time, see there;
# ``import scipy.linalg.cython_blas`` still gives those modules, only the attribute
# ``scipy.linalg.cython_blas`` of a scipy.linalg imported later is not set: nothing reads it)
preload_blas()
