"""The engine: building compiled flights from a case and flying them."""

from ..kernels.jit import preload_blas

# before the engine's kernel modules import numba (a saving of start-up time, see there)
preload_blas()
