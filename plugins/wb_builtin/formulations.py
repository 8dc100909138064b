"""Built-in formulations of the equations of motion (plugin kind ``formulations``).

A formulation owns the state's meaning and writes its rates into the generated right-hand
side from the composed acceleration. Cowell's is the only one built: the state block is
Cartesian (R, V, m and the adjoints, :mod:`workbench.kernels.layout`), so the force
kernels see it as it is. Orbit elements (variation of parameters) and Encke are later
formulations on the same interface: their ``emit_rates`` turns the perturbing
acceleration into element or deviation rates, and their ``cartesian = False`` makes the
engine hand the force kernels a Cartesian copy of the state.
"""

from __future__ import annotations

from workbench.kernels.layout import IC, ILM, ILR, ILV, IM, IMD, IR, IV


class Cowell:
    """Cowell's method: R' = V, V' = a (sum of the terms), m' = eps mdot; the adjoints and
    the variational equations from the composed Jacobian."""

    description = "Cowell: Cartesian R, V, m integrated directly (TN D-7543 eqs. (45))"
    options = ()
    cartesian = True
    supports_costates = True
    # the vectors of the state block whose relative errors the step control measures
    # (position, velocity, mass, primer, position adjoint, lambda_m; not c, mdot0, lambda_c)
    error_groups = ((IR, 3), (IV, 3), (IM, 1), (ILV, 3), (ILR, 3), (ILM, 1))

    def emit_rates(self, emit, indent: int) -> None:
        """The state rates from ``ax, ay, az`` and ``eps * mdot`` (generated code)."""
        emit(f"dy[{IR}] = y[{IV}]\ndy[{IR + 1}] = y[{IV + 1}]\ndy[{IR + 2}] = y[{IV + 2}]", indent)
        emit(f"dy[{IV}] = ax\ndy[{IV + 1}] = ay\ndy[{IV + 2}] = az", indent)
        emit(f"dy[{IM}] = eps * mdot\ndy[{IC}] = 0.0\ndy[{IMD}] = 0.0", indent)
