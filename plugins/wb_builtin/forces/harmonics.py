"""Spherical-harmonic gravity of the central body to degree and order 16 (MAESTRO's FIELD2,
CR-132910 l. 3430-3486; OBSET's fields, l. 6154-6256).

The field's acceleration (the central GM/r left to the point-mass term) in the body's
true equator and prime meridian, turned into the integration frame:
``a = Q^T a_bf(Q R)`` with ``Q = B(t) F``, F the constant rotation from the integration
frame (icrf, J2000 ecliptic or EME1950) to EME1950 and B(t) MAESTRO's body frame at the
absolute time epoch + t (M50LEQ for the Moon, M50JPM for Mars and Jupiter, M50EPM for the
Earth; :mod:`workbench.kernels.frames`). The Jacobian is ``Q^T (da_bf/dx) Q``, the
gradient by the complex step of :mod:`workbench.kernels.harmonics` (exact to rounding);
the body's rotation makes the term depend on t. The field is smooth everywhere outside the
body: it has no discontinuity to declare as an event.

Fields: ``lunar-l1`` (Houston L1, 3 x 3), ``jpl-15x8`` (JPL, lunar), ``mars-1971`` (Mars,
4 x 3), as printed (:mod:`workbench.gravity_fields`), or ``user`` with ``file`` (lines
``n m C S``, degree <= 16); ``degree`` and ``order`` truncate them (NMOD, MMOD). GM is the
central body's (the header's mu), the reference radius the field's (Table I radii).

Block: [frame code, epoch, R, nmin, nmax, mmax, F (9, row-major), 0] + C (N+1)^2 + S (N+1)^2.
"""

from __future__ import annotations

import numpy as np

from workbench import gravity_fields as gf
from workbench.kernels import harmonics as H
from workbench.kernels.frames import BODY_FRAMES, body_matrix
from workbench.plugin import P_MU, ForceKernels, ForceTerm, Option, kernel

HEAD = 16
FRAMES = ("icrf", "ecliptic", "eme1950")


@kernel
def rotation(t, p, o):
    """Q: the integration frame -> the body's equator and prime meridian at epoch + t."""
    F = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            F[i, j] = p[o + 6 + 3 * i + j]
    code = int(p[o])
    if code == 0:
        return F
    return body_matrix(code, 51545.0 + (p[o + 1] + t) / 86400.0) @ F


@kernel
def acceleration(t, y, u, p, o, d, od):
    Q = rotation(t, p, o)
    xb = Q[0, 0] * y[0] + Q[0, 1] * y[1] + Q[0, 2] * y[2]
    yb = Q[1, 0] * y[0] + Q[1, 1] * y[1] + Q[1, 2] * y[2]
    zb = Q[2, 0] * y[0] + Q[2, 1] * y[1] + Q[2, 2] * y[2]
    a = H.acceleration(xb, yb, zb, p[P_MU], p[o + 2], int(p[o + 3]), int(p[o + 4]), int(p[o + 5]), p, o + HEAD)
    return (Q[0, 0] * a[0] + Q[1, 0] * a[1] + Q[2, 0] * a[2], Q[0, 1] * a[0] + Q[1, 1] * a[1] + Q[2, 1] * a[2],
            Q[0, 2] * a[0] + Q[1, 2] * a[1] + Q[2, 2] * a[2])


@kernel
def jacobian(t, y, u, p, o, d, od, J):
    Q = rotation(t, p, o)
    xb = Q[0, 0] * y[0] + Q[0, 1] * y[1] + Q[0, 2] * y[2]
    yb = Q[1, 0] * y[0] + Q[1, 1] * y[1] + Q[1, 2] * y[2]
    zb = Q[2, 0] * y[0] + Q[2, 1] * y[1] + Q[2, 2] * y[2]
    Jb = np.zeros((3, 3))
    H.add_jacobian(xb, yb, zb, p[P_MU], p[o + 2], int(p[o + 3]), int(p[o + 4]), int(p[o + 5]), p, o + HEAD, Jb)
    G = Q.T @ Jb @ Q
    for i in range(3):
        for j in range(3):
            J[i, j] += G[i, j]


class SphericalHarmonics(ForceTerm):
    """Unnormalized spherical harmonics of the central body to degree and order 16 (FIELD2)."""

    description = ("spherical-harmonic gravity to degree/order 16 (MAESTRO FIELD2): lunar L1, JPL 15x8, "
                   "Mars 1971 or a user field; the body's frame from MAESTRO's rotation models")
    options = (
        Option("field", str, "lunar-l1", choices=tuple(gf.FIELDS) + ("user",),
               description="the coefficients (OBSET models 1, 3, 4; user: read from file)"),
        Option("file", str, "", path=True,
               description="user field: a text file of lines 'n m C S' (unnormalized)"),
        Option("degree", int, 16, low=1, high=gf.MAX_DEGREE, description="highest degree kept (NMOD)"),
        Option("order", int, 16, low=0, high=gf.MAX_DEGREE, description="highest order kept (MMOD)"),
        Option("radius", float, None, "m", low=1.0, description="reference radius; default the field's"),
        Option("body_frame", str, "", choices=("", "moon", "mars", "jupiter", "earth", "inertial"),
               description="whose rotation model orients the field; default the field's body (user: moon); "
                           "inertial: the field fixed in the integration frame"),
        Option("frame", str, "", choices=("",) + FRAMES,
               description="the integration frame; default the case ephemeris's (icrf without one)"),
    )
    kernels = ForceKernels(acceleration, jacobian, depends=("r", "t"))

    def __init__(self, **options):
        super().__init__(**options)
        if self.field == "user":
            if not self.file:
                raise ValueError("file: a user field needs the coefficient file (lines 'n m C S')")
            base = gf.read_field(self.file)
        else:
            base = gf.FIELDS[self.field]
        self.data = base.truncated(self.degree, self.order)

    def _frame_matrix(self, frame: str) -> np.ndarray:
        # workbench.frames computes its rotations with compiled kernels at import: loaded
        # here, when a flight is built, so listing and validating plugins loads no numba
        from workbench import frames as _frames

        return _frames.integration_to_eme1950(frame)

    def block(self, values, epoch: float, frame: str) -> list[float]:
        body = values["body_frame"] or self.data.body
        radius = values["radius"] if values["radius"] is not None else self.data.radius
        F = self._frame_matrix(frame)
        n = self.data.degree
        return ([float(BODY_FRAMES[body]), epoch, radius, 1.0, float(n), float(min(values["order"], n))]
                + [float(x) for x in F.ravel()] + [0.0] + self.data.packed())

    def parameters(self, values):
        return self.block(values, 0.0, values["frame"] or "icrf")

    def contribute(self, ctx, label):
        c = super().contribute(ctx, label)
        eph = getattr(ctx, "ephemeris", None)
        frame = self.frame or (getattr(eph, "frame", None) or "icrf")
        if frame not in FRAMES:
            raise ValueError(f"frame: the field needs a fixed integration frame ({', '.join(FRAMES)}); "
                             f"the case's ephemeris frame is {frame!r}")

        def pack(inputs, y0):
            return self.block(self.option_values(inputs, label), inputs.get("epoch", 0.0), frame)

        c.pack = pack
        return c
