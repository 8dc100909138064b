"""Built-in force terms: each a plugin with its own numba kernels (acceleration,
Jacobian, optionally Hessian and vector-Jacobian product) and parameter block."""
