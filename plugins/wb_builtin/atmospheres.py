"""Built-in atmosphere models (plugin kind ``atmospheres``), each a *service*: a kernel the
generated right-hand side evaluates once per call and hands to the terms that need it."""

from __future__ import annotations

import math

from workbench.kernels.atmosphere1962 import atmosphere_array, atmosphere_derivatives
from workbench.plugin import P_RADIUS, Contribution, ServiceKernels, kernel


@kernel
def us1962_service(t, y, p, o):
    """(T, p, rho, a, dT/dh, dp/dh, drho/dh, da/dh) at the altitude r - P_RADIUS."""
    r = math.sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2])
    return atmosphere_derivatives(max(r - p[P_RADIUS], -5000.0))


class USStandard1962:
    """The 1962 U.S. Standard Atmosphere, 0-700 km (NBODY's WICAO, l. 182, 1290).

    Molecular-scale temperature, pressure, density and speed of sound against geometric
    altitude, with their altitude derivatives; vacuum above 700 km; below its -5 km floor
    the floor values. See :mod:`workbench.kernels.atmosphere1962`.
    """

    description = "1962 U.S. Standard Atmosphere, 0-700 km (NBODY's WICAO)"
    options = ()
    kernels = ServiceKernels(us1962_service, 8)

    def state(self, altitude):
        """``(T, p, rho, a)`` (K, Pa, kg/m^3, m/s) at geometric altitude(s) in m."""
        return atmosphere_array(altitude)

    def contribute(self, ctx=None, label=""):
        return Contribution("service", "us1962", self.kernels)
