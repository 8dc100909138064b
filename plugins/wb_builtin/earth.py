"""Built-in Earth-environment force models: oblateness, rotation, aerodynamics.

Each switches compiled terms of :mod:`workbench.kernels.earth_forces` on by writing its
constants into the stage parameter vector (``configure``), independently of the others,
as NBODY's OBLATE and ROTATE flags and its aerodynamic inputs do (l. 1285-1290, 1321-1329).
"""

from __future__ import annotations

from workbench.kernels.layout import P_AE, P_ATMOS, P_EARTH, P_J2, P_J3, P_J4, P_OBLATE, P_OMEGA
from workbench.kernels.oblate_earth import AE, J2, J3, J4, OMEGA_EARTH
from workbench.options import Option
from workbench.registry import default_registry


class OblateEarth:
    """Zonal harmonics J2, J3, J4 of the Earth, eqs. (29)-(31) (NBODY's OBLATE = T).

    Table I: a_e = 6 378 160 m, J2 = 1082.7e-6, J3 = -2.56e-6, J4 = -1.58e-6. The frame
    must be Earth-equatorial (l. 367). The optimal-control law ignores the terms (l. 462).
    """

    description = "oblate Earth: J2, J3, J4 zonal harmonics, eqs. (29)-(31) (OBLATE); Table I"
    options = (
        Option("j2", float, J2, description="second zonal coefficient"),
        Option("j3", float, J3, description="third zonal coefficient"),
        Option("j4", float, J4, description="fourth zonal coefficient"),
        Option("radius", float, AE, "m", low=1.0, description="equatorial radius a_e of the harmonics"),
    )

    def __init__(self, j2=J2, j3=J3, j4=J4, radius=AE):
        self.j2, self.j3, self.j4, self.radius = j2, j3, j4, radius

    def configure(self, p):
        p[P_EARTH] = 1.0
        p[P_OBLATE] = 1.0
        p[P_AE], p[P_J2], p[P_J3], p[P_J4] = self.radius, self.j2, self.j3, self.j4


class EarthRotation:
    """Rotation of the central body and its atmosphere about +z (NBODY's ROTATE = T).

    Enters the air-relative velocity of eq. (34) (drag, lift, specified thrust angles) and
    the Earth-fixed initial conditions, eqs. (126)-(127), (133). Table I: 7.29211515e-5 rad/s.
    """

    description = "rotating Earth and atmosphere, eq. (34) (ROTATE); Table I rate"
    options = (
        Option("rate", float, OMEGA_EARTH, "rad/s", low=0.0, description="rotation rate omega_r"),
    )

    def __init__(self, rate=OMEGA_EARTH):
        self.rate = rate

    def configure(self, p):
        p[P_OMEGA] = self.rate


class Aerodynamics:
    """Drag and lift of the stage's Mach tables and the back-pressure thrust loss.

    Drag opposite the air-relative velocity and lift in the V_r, H_r, B frame, eqs.
    (32)-(39), with coefficients from the vehicle's Mach tables (``vehicle.aerodynamics``:
    CD0C, CDIC, CLC, eqs. (23)-(26)) and each stage's ``reference_area``; the thrust loss
    ``p A_e`` of eqs. (21), (22), (40) with its ``exit_area``. The atmosphere is a plugin
    of kind ``atmospheres`` (the 1962 U.S. Standard Atmosphere by default, NBODY's WICAO);
    it rotates with the central body when ``earth-rotation`` is used.
    """

    description = "drag and lift from Mach tables, p A_e thrust loss, eqs. (21)-(26), (32)-(40)"
    options = (
        Option("atmosphere", str, "us1962", plugin_kind="atmospheres",
               description="atmosphere model (workbench plugins: atmospheres)"),
    )

    def __init__(self, atmosphere="us1962"):
        self.atmosphere = default_registry().get("atmospheres", atmosphere)()

    def configure(self, p):
        p[P_EARTH] = 1.0
        p[P_ATMOS] = float(self.atmosphere.kernel)
