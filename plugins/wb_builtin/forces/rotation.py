"""Rotation of the central body and its atmosphere (NBODY's ROTATE = T)."""

from __future__ import annotations

from workbench.kernels.oblate_earth import OMEGA_EARTH
from workbench.plugin import ForceTerm, Option


class EarthRotation(ForceTerm):
    """Rotation of the central body and its atmosphere about +z (NBODY's ROTATE = T).

    No acceleration of its own (the frame is inertial): it sets the rotation rate of the
    header, which enters the air-relative velocity of eq. (34) (drag, lift, specified
    thrust angles) and the Earth-fixed initial conditions, eqs. (126)-(127), (133).
    Table I: 7.29211515e-5 rad/s.
    """

    description = "rotating Earth and atmosphere, eq. (34) (ROTATE); Table I rate"
    options = (
        Option("rate", float, OMEGA_EARTH, "rad/s", low=0.0, description="rotation rate omega_r"),
    )
    kernels = None

    def header(self, values):
        return {"omega": values["rate"]}
