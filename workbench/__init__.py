"""Trajectory workbench: NBODY and MAESTRO re-implemented, with a plugin registry."""

__version__ = "0.1.0"
