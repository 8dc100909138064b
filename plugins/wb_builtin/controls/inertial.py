"""An inertially fixed thrust direction: the spin axis or thrust held at a right ascension
and declination of the case's frame over the stage (MAESTRO's midcourse burn, ATT from
RAI/DECI, CR-132910 l. 3588, 4674; mode 5, MCVERF).

    T = (cos dec cos ra, cos dec sin ra, sin dec)

Parameter block (SI, unitless): the unit vector, packed per flight from the inputs
``stage[i].right_ascension`` and ``stage[i].declination`` (rad), so one compiled stage
serves every direction. The direction depends on nothing in the state, so its Jacobian
over (R, V, Lambda) is zero and no adjoint equations are carried.
"""

from __future__ import annotations

import math

from workbench.plugin import ControlKernels, Contribution, kernel


@kernel
def inertial_direction(t, y, p, o, d, od):
    return p[o], p[o + 1], p[o + 2]


@kernel
def inertial_jacobian(t, y, p, o, d, od, U):
    return  # the fixed direction: dT/d(R, V, Lambda) = 0


def unit_vector(ra: float, dec: float) -> tuple[float, float, float]:
    """The unit vector of right ascension ``ra`` and declination ``dec`` (rad)."""
    return (math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec))


class InertialDirection:
    """Thrust along a fixed direction of the case's frame (``steering: inertial``)."""

    description = "thrust along a fixed inertial direction (right_ascension, declination of the case's frame)"
    options = ()

    def contribute(self, ctx, label=""):
        i = ctx.stage.index

        def pack(inputs, y0):
            return unit_vector(inputs.get(f"stage[{i}].right_ascension", 0.0),
                               inputs.get(f"stage[{i}].declination", 0.0))

        return Contribution("control", "inertial",
                            ControlKernels(inertial_direction, inertial_jacobian, depends=()),
                            size=3, pack=pack)
