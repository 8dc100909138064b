"""A force plugin that gives only its acceleration: drag in an exponential atmosphere,
a = -(1/2) rho0 exp(-(r - R)/H) C_d (A/m) |V| V (no Jacobian, no Hessian, no fast path).
Used to check the engine's compiled fallbacks (tests/dynamics/test_fallbacks.py)."""

import math

from workbench.plugin import ForceKernels, ForceTerm, Option, P_RADIUS, kernel


@kernel
def acceleration(t, y, u, p, o, d, od):
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    rho = p[o] * math.exp(-(r - p[P_RADIUS]) / p[o + 1])
    v = math.sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5])
    k = -0.5 * rho * p[o + 2] * v / y[6]
    return k * y[3], k * y[4], k * y[5]


class ExponentialDrag(ForceTerm):
    description = "drag in an exponential atmosphere (test plugin: acceleration only)"
    options = (
        Option("density", float, 1.2e-9, "kg/m^3", description="density at the reference radius"),
        Option("scale_height", float, 60e3, "m", description="scale height H"),
        Option("drag_area", float, 20.0, "m^2", description="C_d A"),
    )
    kernels = ForceKernels(acceleration, depends=("r", "v", "m"))
    category = "surface"

    def parameters(self, values):
        return (values["density"], values["scale_height"], values["drag_area"])
