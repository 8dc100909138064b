"""The thrust direction of MAESTRO's engines (MOTORS' attitude ATT, l. 5166-5168): a fixed
inertial unit vector, or the velocity or anti-velocity direction; shared by the tabular and
the impulsive engine."""

from __future__ import annotations

import math

from workbench.plugin import Option

DIRECTIONS = ("fixed", "velocity", "anti-velocity")


def options(what: str) -> tuple[Option, ...]:
    """The direction and attitude options of an engine (``what``: "thrust" or "impulse")."""
    return (
        Option("direction", str, "fixed", choices=DIRECTIONS,
               description=f"{what} direction: fixed (attitude), velocity or anti-velocity"),
        Option("attitude_x", float, 1.0, "1", description="attitude (ATT), x component (normalized)"),
        Option("attitude_y", float, 0.0, "1", description="attitude, y component"),
        Option("attitude_z", float, 0.0, "1", description="attitude, z component"),
    )


def block(values, plugin: str) -> list[float]:
    """[mode, ux, uy, uz]: the direction's index in DIRECTIONS and the unit attitude."""
    ax, ay, az = values["attitude_x"], values["attitude_y"], values["attitude_z"]
    norm = math.sqrt(ax * ax + ay * ay + az * az)
    if values["direction"] == "fixed" and not norm > 0.0:
        raise ValueError(f"{plugin}: attitude_x, attitude_y, attitude_z: the attitude is the zero vector")
    norm = norm or 1.0
    return [float(DIRECTIONS.index(values["direction"])), ax / norm, ay / norm, az / norm]
