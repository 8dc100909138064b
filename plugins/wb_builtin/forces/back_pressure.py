"""The back-pressure loss of a rocket in the atmosphere, -p A_e / m along the thrust
(TN D-7543 eqs. (21), (22), (40)), as a force term of its own.

Contributed by the ``chemical`` propulsion for a stage with an exit area when the case
has an atmosphere (the ``aerodynamics`` force's). With u = 0 while the engine is off the
term vanishes by itself. Jacobian: ``d/dR = -(A_e/m) u (dp/dh) R^T / r``,
``d/dm = (p A_e/m^2) u``, ``d/du = -(p A_e/m) I``. Outside NBODY's reduced adjoints
(an air term, l. 462).
"""

from __future__ import annotations

import math

from workbench.plugin import Contribution, ForceKernels, kernel


@kernel
def acceleration(t, y, u, p, o, d, od, sv):
    k = -sv[1] * p[o] / y[6]
    return k * u[0], k * u[1], k * u[2]


@kernel
def jacobian(t, y, u, p, o, d, od, sv, J):
    ae, m = p[o], y[6]
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    dp = sv[5]
    for i in range(3):
        for j in range(3):
            J[i, j] += -ae / m * u[i] * dp * y[j] / r
        J[i, 6] += sv[1] * ae / (m * m) * u[i]
        J[i, 7 + i] += -sv[1] * ae / m


KERNELS = ForceKernels(acceleration, jacobian, depends=("r", "m", "u"), services=("atmosphere",))


def contribution(stage_index: int, atmosphere: Contribution) -> Contribution:
    """The term for stage ``stage_index`` (its exit area is ``stage[i].exit_area``)."""
    return Contribution("force", "back-pressure", KERNELS, size=1,
                        pack=lambda inputs, y0: (inputs.get(f"stage[{stage_index}].exit_area", 0.0),),
                        services={"atmosphere": atmosphere}, label=f"stage[{stage_index}].back-pressure",
                        category="thrust")
