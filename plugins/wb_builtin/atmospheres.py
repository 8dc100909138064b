"""Built-in atmosphere models (plugin kind ``atmospheres``)."""

from __future__ import annotations

from workbench.kernels.atmosphere1962 import atmosphere_array
from workbench.kernels.earth_forces import ATM_US1962


class USStandard1962:
    """The 1962 U.S. Standard Atmosphere, 0-700 km (NBODY's WICAO, l. 182, 1290).

    Molecular-scale temperature, pressure, density and speed of sound against geometric
    altitude; vacuum above 700 km. See :mod:`workbench.kernels.atmosphere1962`.
    """

    description = "1962 U.S. Standard Atmosphere, 0-700 km (NBODY's WICAO)"
    options = ()
    kernel = ATM_US1962

    def state(self, altitude):
        """``(T, p, rho, a)`` (K, Pa, kg/m^3, m/s) at geometric altitude(s) in m."""
        return atmosphere_array(altitude)
